//! The graph of a crate's files: which file names what another defines, read from the code
//! (`use` trees and paths through `crate::`, `super::`, `self::` and child modules, followed
//! through the imports that re-export them), with comments, string literals and test code
//! left out (an inline `#[cfg(test)] mod NAME {` to the end of its file, and the files a
//! `#[cfg(test)] mod NAME;` declares); and its circles, the strongly connected components of
//! two or more files (Tarjan). A reading of the text, not of the compiler's resolution: it
//! knows modules, imports and inline modules, which is what the workspace's files use.

use std::collections::{BTreeMap, BTreeSet};

/// A module path from the crate root (`["scene", "time"]`).
type ModPath = Vec<String>;

/// The code of `text` without comments, string literals and its inline test module.
fn code(text: &str) -> String {
    let inline_test = text.match_indices("#[cfg(test)]").find(|(i, m)| {
        let next = text[i + m.len()..].trim_start();
        let next = next.strip_prefix("pub ").unwrap_or(next);
        next.strip_prefix("mod ").is_some_and(|n| {
            n.trim_start_matches(|c: char| c.is_alphanumeric() || c == '_')
                .trim_start()
                .starts_with('{')
        })
    });
    let text = inline_test.map_or(text, |(i, _)| &text[..i]);
    let (mut out, mut chars) = (String::new(), text.chars().peekable());
    while let Some(c) = chars.next() {
        match (c, chars.peek()) {
            ('/', Some('/')) => {
                for c in chars.by_ref() {
                    if c == '\n' {
                        out.push('\n');
                        break;
                    }
                }
            }
            ('/', Some('*')) => {
                let mut last = ' ';
                for c in chars.by_ref() {
                    if last == '*' && c == '/' {
                        break;
                    }
                    last = c;
                }
            }
            ('"', _) => {
                let mut escaped = false;
                for c in chars.by_ref() {
                    if c == '"' && !escaped {
                        break;
                    }
                    escaped = c == '\\' && !escaped;
                }
                out.push_str("\"\"");
            }
            _ => out.push(c),
        }
    }
    out
}

/// The paths a `use` tree names (`a::{b, c::d as e}` gives `a::b` and `a::c::d`), each with
/// the name it binds.
fn use_paths(tree: &str) -> Vec<(ModPath, String)> {
    fn expand(prefix: &[String], tree: &str, out: &mut Vec<(ModPath, String)>) {
        let tree = tree.trim();
        let Some(open) = tree.find('{') else {
            let (path, alias) = tree.split_once(" as ").unwrap_or((tree, ""));
            let mut p = prefix.to_vec();
            p.extend(
                path.split("::")
                    .map(str::trim)
                    .filter(|s| !s.is_empty())
                    .map(String::from),
            );
            let name = if alias.is_empty() {
                p.last().cloned().unwrap_or_default()
            } else {
                alias.trim().to_string()
            };
            if !p.is_empty() {
                out.push((p, name));
            }
            return;
        };
        let mut head = prefix.to_vec();
        head.extend(
            tree[..open]
                .split("::")
                .map(str::trim)
                .filter(|s| !s.is_empty())
                .map(String::from),
        );
        let body = &tree[open + 1..tree.rfind('}').unwrap_or(tree.len())];
        let (mut depth, mut start) = (0, 0);
        for (i, c) in body.char_indices().chain([(body.len(), ',')]) {
            match c {
                '{' => depth += 1,
                '}' => depth -= 1,
                ',' if depth == 0 => {
                    let part = body[start..i].trim();
                    if part == "self" {
                        out.push((head.clone(), head.last().cloned().unwrap_or_default()));
                    } else if !part.is_empty() {
                        expand(&head, part, out);
                    }
                    start = i + 1;
                }
                _ => {}
            }
        }
    }
    let mut out = Vec::new();
    expand(&[], tree, &mut out);
    out
}

/// One file: its module, its code, the child modules it declares from files, and its inline
/// modules as `(start, end, name)` byte spans of the code.
struct File {
    module: ModPath,
    code: String,
    children: BTreeSet<String>,
    inline: Vec<(usize, usize, String)>,
}

impl File {
    fn new(module: ModPath, text: &str) -> Self {
        let code = code(text);
        let mut children = BTreeSet::new();
        let mut inline = Vec::new();
        for (at, _) in code.match_indices("mod ") {
            if at > 0 && code[..at].ends_with(|c: char| c.is_alphanumeric() || c == '_') {
                continue;
            }
            let rest = &code[at + 4..];
            let name: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            let after = rest[name.len()..].trim_start();
            if after.starts_with(';') {
                children.insert(name);
            } else if after.starts_with('{') {
                let open = at + 4 + rest.len() - after.len();
                let mut depth = 0;
                for (i, c) in code[open..].char_indices() {
                    depth += match c {
                        '{' => 1,
                        '}' => -1,
                        _ => 0,
                    };
                    if depth == 0 {
                        inline.push((open, open + i, name));
                        break;
                    }
                }
            }
        }
        File {
            module,
            code,
            children,
            inline,
        }
    }

    /// The module at byte `at` of the code (inside inline modules).
    fn module_at(&self, at: usize) -> ModPath {
        let mut m = self.module.clone();
        m.extend(
            self.inline
                .iter()
                .filter(|(a, b, _)| *a <= at && at < *b)
                .map(|s| s.2.clone()),
        );
        m
    }

    /// `path` as seen from `module`, from the crate root; `None` when it leaves the crate.
    fn absolute(&self, module: &[String], path: &[String]) -> Option<ModPath> {
        let first = path.first()?;
        let mut base = module.to_vec();
        let mut rest = path;
        match first.as_str() {
            "crate" => {
                base.clear();
                rest = &path[1..];
            }
            "super" | "self" => {
                while let Some(s) = rest.first().filter(|s| *s == "super" || *s == "self") {
                    if s == "super" {
                        base.pop();
                    }
                    rest = &rest[1..];
                }
            }
            name if module == self.module && self.children.contains(name) => {}
            _ => return None,
        }
        base.extend(rest.iter().cloned());
        Some(base)
    }

    /// Every path the code names, with the byte at which it is named.
    fn paths(&self) -> Vec<(usize, ModPath)> {
        let mut out = Vec::new();
        let mut rest_code = self.code.clone();
        let mut from = 0;
        while let Some(i) = self.code[from..].find("use ") {
            let at = from + i;
            let word_start =
                at == 0 || !self.code[..at].ends_with(|c: char| c.is_alphanumeric() || c == '_');
            let end = self.code[at..]
                .find(';')
                .map_or(self.code.len(), |e| at + e);
            if word_start {
                out.extend(
                    use_paths(&self.code[at + 4..end])
                        .into_iter()
                        .map(|(p, _)| (at, p)),
                );
                rest_code.replace_range(at..end, &" ".repeat(end - at));
            }
            from = end.max(at + 4).min(self.code.len());
        }
        let bytes = rest_code.as_bytes();
        let ident = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
        let mut i = 0;
        while i < bytes.len() {
            if ident(bytes[i]) && (i == 0 || !ident(bytes[i - 1]) && bytes[i - 1] != b':') {
                let mut j = i;
                while j < bytes.len()
                    && (ident(bytes[j])
                        || rest_code[j..].starts_with("::")
                            && bytes.get(j + 2).is_some_and(|&c| ident(c)))
                {
                    j += if bytes[j] == b':' { 2 } else { 1 };
                }
                let path: ModPath = rest_code[i..j].split("::").map(String::from).collect();
                if path.len() > 1 {
                    out.push((i, path));
                }
                i = j.max(i + 1);
            } else {
                i += 1;
            }
        }
        out
    }
}

/// The crate's files by module, the names each module imports (`None`: from another crate)
/// and the file graph.
pub struct Crate {
    files: BTreeMap<ModPath, (String, File)>,
    imports: BTreeMap<ModPath, BTreeMap<String, Option<ModPath>>>,
}

impl Crate {
    /// A crate from its files: `(path relative to the source root, text)`.
    pub fn new(sources: &[(String, String)]) -> Self {
        let module_of = |rel: &str| -> ModPath {
            let mut m: ModPath = rel
                .trim_end_matches(".rs")
                .split('/')
                .map(String::from)
                .collect();
            if matches!(m.last().map(String::as_str), Some("mod" | "lib" | "main")) {
                m.pop();
            }
            m
        };
        let mut files: BTreeMap<ModPath, (String, File)> = sources
            .iter()
            .map(|(rel, text)| {
                (
                    module_of(rel),
                    (rel.clone(), File::new(module_of(rel), text)),
                )
            })
            .collect();
        // Files only tests compile: those a `#[cfg(test)] mod NAME;` declares, and below them.
        let mut test_only = Vec::new();
        for (rel, text) in sources {
            for (at, _) in text.match_indices("#[cfg(test)]") {
                let next = text[at + 12..].trim_start();
                let next = next.strip_prefix("pub ").unwrap_or(next);
                if let Some(decl) = next.strip_prefix("mod ").and_then(|d| d.split_once(';')) {
                    if !decl.0.contains('{') {
                        let mut m = module_of(rel);
                        m.push(decl.0.trim().to_string());
                        test_only.push(m);
                    }
                }
            }
        }
        files.retain(|m, _| !test_only.iter().any(|t| m.starts_with(t)));
        let imports = files
            .iter()
            .map(|(m, (_, f))| (m.clone(), imports(f)))
            .collect();
        Crate { files, imports }
    }

    /// The file that defines what the absolute `path` names, through imports.
    fn resolve(&self, path: &[String], depth: usize) -> Option<&str> {
        let k = (0..=path.len())
            .rev()
            .find(|&k| self.files.contains_key(&path[..k]))?;
        let (rel, _) = &self.files[&path[..k]];
        if let (Some(name), true) = (path.get(k), depth < 16) {
            if let Some(target) = self.imports.get(&path[..k]).and_then(|i| i.get(name)) {
                let Some(target) = target else {
                    return None;
                };
                let mut full = target.clone();
                full.extend(path[k + 1..].iter().cloned());
                return self.resolve(&full, depth + 1).or(Some(rel));
            }
        }
        Some(rel)
    }

    /// Each file outside test code, with its code (no comments, strings or test modules).
    pub fn code(&self) -> impl Iterator<Item = (&str, &str)> {
        self.files
            .values()
            .map(|(rel, f)| (rel.as_str(), f.code.as_str()))
    }

    /// Each file and the files it names.
    pub fn graph(&self) -> BTreeMap<String, BTreeSet<String>> {
        let mut g = BTreeMap::new();
        for (rel, f) in self.files.values() {
            let mut to = BTreeSet::new();
            for (at, path) in f.paths() {
                let module = f.module_at(at);
                if let Some(target) = f.absolute(&module, &path).and_then(|p| self.resolve(&p, 0)) {
                    if target != rel {
                        to.insert(target.to_string());
                    }
                }
            }
            g.insert(rel.clone(), to);
        }
        g
    }
}

/// The names a file's own module imports, each to the absolute path it names (`None` for
/// another crate's).
fn imports(f: &File) -> BTreeMap<String, Option<ModPath>> {
    let mut out = BTreeMap::new();
    for (at, _) in f.code.match_indices("use ") {
        if at > 0 && f.code[..at].ends_with(|c: char| c.is_alphanumeric() || c == '_') {
            continue;
        }
        let end = f.code[at..].find(';').map_or(f.code.len(), |e| at + e);
        if f.module_at(at) != f.module {
            continue;
        }
        for (path, name) in use_paths(&f.code[at + 4..end]) {
            if name != "*" {
                out.insert(name, f.absolute(&f.module, &path));
            }
        }
    }
    out
}

/// The strongly connected components of two or more nodes of `g` (Tarjan), each sorted.
pub fn circles(g: &BTreeMap<String, BTreeSet<String>>) -> Vec<Vec<String>> {
    struct Walk<'a> {
        g: &'a BTreeMap<String, BTreeSet<String>>,
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        out: Vec<Vec<String>>,
    }
    impl<'a> Walk<'a> {
        fn visit(&mut self, v: &'a str) {
            let n = self.index.len();
            self.index.insert(v, n);
            self.low.insert(v, n);
            self.stack.push(v);
            for w in self.g.get(v).into_iter().flatten() {
                let w = w.as_str();
                if !self.index.contains_key(w) {
                    self.visit(w);
                    let lw = self.low[w];
                    let lv = self.low.get_mut(v).expect("visited");
                    *lv = (*lv).min(lw);
                } else if self.stack.contains(&w) {
                    let iw = self.index[w];
                    let lv = self.low.get_mut(v).expect("visited");
                    *lv = (*lv).min(iw);
                }
            }
            if self.low[v] == self.index[v] {
                let at = self
                    .stack
                    .iter()
                    .rposition(|&x| x == v)
                    .expect("on the stack");
                let mut comp: Vec<String> = self.stack.drain(at..).map(String::from).collect();
                if comp.len() > 1 {
                    comp.sort();
                    self.out.push(comp);
                }
            }
        }
    }
    let mut walk = Walk {
        g,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        out: Vec::new(),
    };
    for v in g.keys() {
        if !walk.index.contains_key(v.as_str()) {
            walk.visit(v);
        }
    }
    walk.out
}
