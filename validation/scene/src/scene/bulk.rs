//! A fast reader for the bulk of a packing file: the `[[particles]]` and `[[contacts]]` entries
//! as `dem` writes them ([`crate::packing::file::to_toml`]), one `key = number` per
//! line (`n = [a, b]` for a contact normal). A general TOML parser spends about 35 us per disk
//! of a 10^5-disk packing file on them (a quarter of what `dem run` of it takes over 1000
//! steps); this reader takes a small fraction of that.
//!
//! It is a shortcut, never a second grammar: it reads the section only when every line of it is
//! in the plain form above (a bare key of the entry, a decimal number in TOML's own syntax,
//! blank lines and whole-line comments), each entry with its required keys once, and the rest
//! of the file (everything before the first entry and every table after the section) is left
//! to the TOML parser. Anything else (an inline comment, underscores in a number, `inf`, a
//! duplicate or unknown key, a missing one, another table between the entries) gives `None`,
//! and the whole file is then parsed as before, so errors and their messages are the TOML
//! parser's. Decimal numbers are parsed by Rust's correctly rounded `str::parse`, as the TOML
//! parser does, so both paths give the same bits (checked in the tests).

use super::file::{ContactFile, ParticleFile};
use super::pair::Pair;

/// A file split for the fast path: the text the TOML parser still reads, and the entries.
#[derive(Default)]
pub(super) struct Bulk {
    /// The file without the entries: the part before them, then any tables after them.
    pub rest: String,
    /// The `[[particles]]` entries, in order.
    pub particles: Vec<ParticleFile>,
    /// The `[[contacts]]` entries, in order.
    pub contacts: Vec<ContactFile>,
}

/// The entry being read.
enum Entry {
    Particle(ParticleKeys),
    Contact(ContactKeys),
}

/// The keys of a `[[particles]]` entry as read (`None`: not given).
#[derive(Default)]
struct ParticleKeys {
    x: Option<f64>,
    y: Option<f64>,
    r: Option<f64>,
    vx: Option<f64>,
    vy: Option<f64>,
    omega: Option<f64>,
    theta: Option<f64>,
}

/// The keys of a `[[contacts]]` entry as read.
#[derive(Default)]
struct ContactKeys {
    i: Option<usize>,
    j: Option<usize>,
    wall: Option<usize>,
    f_n: Option<f64>,
    f_t: Option<f64>,
    n: Option<[f64; 2]>,
}

/// Sets `slot` once; `None` for a key given twice.
fn once<T>(slot: &mut Option<T>, value: T) -> Option<()> {
    slot.is_none().then(|| *slot = Some(value))
}

impl Entry {
    /// Reads `key = value` into the entry; `None` for anything the fast path does not take.
    fn set(&mut self, key: &str, value: &str) -> Option<()> {
        match self {
            Entry::Particle(p) => {
                let slot = match key {
                    "x" => &mut p.x,
                    "y" => &mut p.y,
                    "r" => &mut p.r,
                    "vx" => &mut p.vx,
                    "vy" => &mut p.vy,
                    "omega" => &mut p.omega,
                    "theta" => &mut p.theta,
                    _ => return None,
                };
                once(slot, number(value)?)
            }
            Entry::Contact(c) => match key {
                "i" => once(&mut c.i, index(value)?),
                "j" => once(&mut c.j, index(value)?),
                "wall" => once(&mut c.wall, index(value)?),
                "f_n" => once(&mut c.f_n, number(value)?),
                "f_t" => once(&mut c.f_t, number(value)?),
                "n" => once(&mut c.n, pair(value)?),
                _ => None,
            },
        }
    }

    /// The finished entry, or `None` when a required key is missing.
    fn finish(self, bulk: &mut Bulk) -> Option<()> {
        match self {
            Entry::Particle(p) => bulk.particles.push(ParticleFile {
                x: p.x?,
                y: p.y?,
                r: p.r?,
                vx: p.vx.unwrap_or_default(),
                vy: p.vy.unwrap_or_default(),
                omega: p.omega.unwrap_or_default(),
                theta: p.theta.unwrap_or_default(),
            }),
            Entry::Contact(c) => bulk.contacts.push(ContactFile {
                i: c.i?,
                j: c.j.into(),
                wall: c.wall.into(),
                f_n: c.f_n?,
                f_t: c.f_t?,
                n: Pair::Plain(c.n?),
            }),
        }
        Some(())
    }
}

/// Whether `s` is one or more ASCII digits.
fn digits(s: &str) -> bool {
    !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit())
}

/// Whether `s` is a TOML decimal integer without sign or underscores: `0` or no leading zero.
fn plain_integer(s: &str) -> bool {
    digits(s) && (s == "0" || !s.starts_with('0'))
}

/// A TOML number in the plain decimal forms, as its integer (`.0` false) or float (`.0`
/// true) reading: `[+-]? int (. digits)? ([eE] [+-]? digits)?`, int without leading zeros.
/// `None` for every other form (underscores, `inf`, `nan`, hexadecimal) and for integers the
/// TOML parser would read as i64 but might overflow. One pass over the bytes (the reader's
/// most frequent call: about ten numbers per disk of a packing file).
fn lex(s: &str) -> Option<(f64, bool)> {
    let b = s.as_bytes();
    let digits_from = |mut k: usize| {
        while b.get(k).is_some_and(u8::is_ascii_digit) {
            k += 1;
        }
        k
    };
    let int_start = usize::from(matches!(b.first(), Some(b'+' | b'-')));
    let mut k = digits_from(int_start);
    let int_len = k - int_start;
    if int_len == 0 || (int_len > 1 && b[int_start] == b'0') {
        return None;
    }
    let mut float = false;
    if b.get(k) == Some(&b'.') {
        let frac = k + 1;
        k = digits_from(frac);
        if k == frac {
            return None;
        }
        float = true;
    }
    if matches!(b.get(k), Some(b'e' | b'E')) {
        let sign = usize::from(matches!(b.get(k + 1), Some(b'+' | b'-')));
        let exponent = k + 1 + sign;
        k = digits_from(exponent);
        if k == exponent {
            return None;
        }
        float = true;
    }
    // An integer of up to 15 digits fits i64 and converts to f64 exactly as it parses.
    if k != b.len() || (!float && int_len > 15) {
        return None;
    }
    Some((s.parse().ok()?, float))
}

/// A float key's value (TOML integers read as floats, as serde does).
fn number(s: &str) -> Option<f64> {
    lex(s).map(|(x, _)| x)
}

/// An index key's value: a plain non-negative integer.
fn index(s: &str) -> Option<usize> {
    (plain_integer(s) && s.len() <= 15).then(|| s.parse().ok())?
}

/// `[a, b]` of two finite numbers written as floats ([`Pair::Plain`], as the writer puts a
/// contact normal); `None` for integers or a value beyond f64's range, left to the TOML
/// parser, whose values then show as written in the validator's messages.
fn pair(s: &str) -> Option<[f64; 2]> {
    let inner = s.strip_prefix('[')?.strip_suffix(']')?;
    let (a, b) = inner.split_once(',')?;
    let value = |t: &str| match lex(t.trim_matches([' ', '\t'])) {
        Some((x, true)) if x.is_finite() => Some(x),
        _ => None,
    };
    Some([value(a)?, value(b)?])
}

/// The entry a line begins (`[[particles]]` or `[[contacts]]` as the writer puts them), if
/// it begins one.
fn entry_of(line: &str) -> Option<Entry> {
    match line.trim_end_matches(['\n', '\r']) {
        "[[particles]]" => Some(Entry::Particle(ParticleKeys::default())),
        "[[contacts]]" => Some(Entry::Contact(ContactKeys::default())),
        _ => None,
    }
}

/// Splits `text` for the fast path (see the module documentation); `None`: parse it whole.
pub(super) fn split(text: &str) -> Option<Bulk> {
    let mut splitter = Splitter::default();
    for line in text.split_inclusive('\n') {
        splitter.line(line)?;
    }
    splitter.finish()
}

/// [`split`] of the text `reader` gives, read a line at a time: the file is never held whole
/// (a 10^6-disk packing file is about 465 bytes per disk). `None` also when the text is not
/// UTF-8 or cannot be read; the caller then reads it whole, which reports what is wrong.
pub(super) fn split_reader(mut reader: impl std::io::BufRead) -> Option<Bulk> {
    use std::io::{BufRead, Read};
    let mut splitter = Splitter::default();
    let mut line = String::new();
    loop {
        line.clear();
        let read = reader.by_ref().take(MAX_LINE).read_line(&mut line).ok()?;
        if read == 0 {
            return splitter.finish();
        }
        if read as u64 == MAX_LINE && !line.ends_with('\n') {
            // Not a line dem writes (`/dev/zero` has none at all).
            return None;
        }
        splitter.line(&line)?;
    }
}

/// The longest line the streamed reader takes, bytes: a packing file's longest is a comment
/// of a few hundred; a longer one sends the file to the whole-text parser, which bounds it.
const MAX_LINE: u64 = 64 * 1024;

/// Where the splitter is in the file.
#[derive(Default)]
enum Part {
    /// Before the first entry: lines go to `rest`.
    #[default]
    Head,
    /// Among the entries.
    Entries(Option<Entry>),
    /// After another table: every line goes to `rest`.
    Tail,
}

/// [`split`], fed one line at a time (each with its line ending).
#[derive(Default)]
struct Splitter {
    bulk: Bulk,
    part: Part,
}

impl Splitter {
    /// Takes the next line; `None`: the file is not in the fast path's form.
    fn line(&mut self, line: &str) -> Option<()> {
        let entry = match &mut self.part {
            Part::Entries(entry) => entry,
            Part::Head if let Some(first) = entry_of(line) => {
                self.part = Part::Entries(Some(first));
                return Some(());
            }
            Part::Head | Part::Tail => {
                self.bulk.rest.push_str(line);
                return Some(());
            }
        };
        let plain = line.trim_end_matches(['\n', '\r']);
        let trimmed = plain.trim_matches([' ', '\t']);
        if trimmed.is_empty() || trimmed.starts_with('#') {
            return Some(());
        }
        if let Some(next) = entry_of(plain) {
            if let Some(done) = entry.replace(next) {
                done.finish(&mut self.bulk)?;
            }
        } else if trimmed.starts_with('[') {
            // Another table: it and everything after it go to the TOML parser.
            if let Some(done) = entry.take() {
                done.finish(&mut self.bulk)?;
            }
            self.part = Part::Tail;
            self.bulk.rest.push_str(line);
        } else {
            let (key, value) = trimmed.split_once('=')?;
            entry.as_mut()?.set(
                key.trim_matches([' ', '\t']),
                value.trim_matches([' ', '\t']),
            )?;
        }
        Some(())
    }

    /// The split file; `None` when it has no entries (nothing for the fast path) or its last
    /// entry is incomplete.
    fn finish(mut self) -> Option<Bulk> {
        match self.part {
            Part::Head => None,
            Part::Entries(entry) => {
                if let Some(done) = entry {
                    done.finish(&mut self.bulk)?;
                }
                Some(self.bulk)
            }
            Part::Tail => Some(self.bulk),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{fast_file, fast_parse, file::SceneFile};
    use super::split_reader;
    use proptest::prelude::*;

    /// A small packing file in the writer's form: the head, three particles, a pair and a wall
    /// contact, and a table after them.
    fn packing(particles: &str, contacts: &str, tail: &str) -> String {
        format!(
            "# a packing\nformat_version = 2\nparticle_count = 3\ncontact_count = 2\n\
             gravity = [0.0, -9.81]\n\n[material]\nkn = 200.0\n\n[time]\ndt = 1e-5\n\n\
             [[walls]]\npoint = [0.0, 0.0]\nnormal = [0.0, 1.0]\n\n{particles}{contacts}{tail}"
        )
    }

    fn particle(x: &str) -> String {
        format!("[[particles]]\nx = {x}\ny = 0.02\nr = 0.01\nvx = 0.0\nvy = -1.5e-5\nomega = 0.0\ntheta = 0.0\n\n")
    }

    const CONTACTS: &str = "[[contacts]]\ni = 0\nj = 1\nf_n = -0.5\nf_t = 0.0\nn = [1.0, -0.0]\n\n\
                            [[contacts]]\ni = 2\nwall = 0\nf_n = -0.25\nf_t = 0.125\nn = [0.0, 1.0]\n";

    fn standard(x: &str, tail: &str) -> String {
        let ps: String = [x, "0.05", "0.08"].iter().map(|x| particle(x)).collect();
        packing(&ps, CONTACTS, tail)
    }

    /// When the fast path reads `text`, it reads what the TOML parser reads, to the bit
    /// (`Debug` of an f64 is its shortest round-trip form, and tells -0.0 from 0.0), and
    /// streamed ([`split_reader`]) it takes the same files and reads the same.
    fn agree(text: &str) -> bool {
        // Streamed through a small buffer, so lines arrive in pieces.
        let streamed = split_reader(std::io::BufReader::with_capacity(7, text.as_bytes()))
            .and_then(fast_file)
            .map(|f| format!("{f:?}"));
        let Some(fast) = fast_parse(text) else {
            assert_eq!(streamed, None, "streamed but not read whole:\n{text}");
            return false;
        };
        assert_eq!(
            streamed,
            Some(format!("{fast:?}")),
            "the stream differs:\n{text}"
        );
        let whole: SceneFile = toml::from_str(text)
            .unwrap_or_else(|e| panic!("the fast path read what TOML rejects ({e}):\n{text}"));
        assert_eq!(format!("{fast:?}"), format!("{whole:?}"), "{text}");
        true
    }

    #[test]
    fn the_writers_form_takes_the_fast_path_and_reads_as_toml_does() {
        assert!(agree(&standard("0.019320099302471722", "")));
        assert!(agree(&standard("0.02", "\n[settle]\ncheck_every = 0.01\n")));
        // TOML's other plain number forms, integers read as floats, and CRLF line ends.
        for x in [
            "1",
            "+1.5",
            "-0.0",
            "1e5",
            "1E-05",
            "2.5e+3",
            "0",
            "123456789012345",
        ] {
            assert!(agree(&standard(x, "")), "{x}");
        }
        assert!(agree(&standard("0.02", "").replace('\n', "\r\n")));
        assert!(agree(&standard("0.02", "").replace("\ny = ", "\n  y  =  ")));
        assert!(agree(
            &standard("0.02", "").replace("f_t = 0.0\n", "# c\nf_t = 0.0\n")
        ));
        // Entries of both arrays in any order.
        assert!(agree(&standard(
            "0.02",
            "\n[[particles]]\nx = 1.0\ny = 1.0\nr = 0.01\n"
        )));
    }

    /// Every form the fast path does not take is left to the TOML parser: the fast path gives
    /// up (and never reads a value the TOML parser would not).
    #[test]
    fn other_forms_are_left_to_the_toml_parser() {
        let base = standard("0.02", "");
        let declined = [
            base.replace("x = 0.02", "x = 0.0_2"),
            base.replace("x = 0.02", "x = 0.02 # inline"),
            base.replace("x = 0.02", "x = 01.5"),
            base.replace("x = 0.02", "x = .5"),
            base.replace("x = 0.02", "x = 5."),
            base.replace("x = 0.02", "x = inf"),
            base.replace("x = 0.02", "x = nan"),
            base.replace("x = 0.02", "x = \"0.02\""),
            base.replace("x = 0.02", "x = 1234567890123456"),
            base.replace("x = 0.02", "x = 0.02\nx = 0.03"),
            base.replace("x = 0.02", "z = 0.02"),
            base.replacen("r = 0.01\n", "", 1),
            base.replace("i = 0\n", "i = -1\n"),
            base.replace("i = 0\n", "i = 0x1\n"),
            base.replace("n = [1.0, -0.0]", "n = [1.0, -0.0, 2.0]"),
            base.replace("n = [1.0, -0.0]", "n = [1.0]"),
            // A normal of integers, or beyond f64's range: the validator's message shows the
            // values as the TOML parser reads them.
            base.replace("n = [1.0, -0.0]", "n = [1, 0]"),
            base.replace("n = [1.0, -0.0]", "n = [1.0, 1e400]"),
            // The entries split by another table: that table and all after it go to the TOML
            // parser, which then holds entries too.
            standard(
                "0.02",
                "\n[settle]\n\n[[particles]]\nx = 1.0\ny = 1.0\nr = 0.01\n",
            ),
            standard(
                "0.02",
                "\n[settle]\n\n[[contacts]]\ni = 0\nj = 2\nf_n = 0.0\nf_t = 0.0\nn = [1.0, 0.0]\n",
            ),
            base.replace("[material]", "particles = []\n[material]"),
        ];
        for text in &declined {
            assert!(!agree(text), "taken by the fast path:\n{text}");
        }
        // Indented or spaced headers: either path, the same result.
        for text in [
            base.replacen("[[particles]]", "[[ particles ]]", 1),
            base.replace("[[contacts]]", "  [[contacts]]"),
        ] {
            let _ = agree(&text);
        }
    }

    /// A stream that is not UTF-8, or fails, is left to the whole-file path (which names the
    /// byte or the error).
    #[test]
    fn unreadable_streams_are_left_to_the_whole_file() {
        let mut bytes = standard("0.02", "").into_bytes();
        let at = bytes.len() - 3;
        bytes[at] = 0xff;
        assert!(split_reader(&bytes[..]).is_none());
        struct Failing;
        impl std::io::Read for Failing {
            fn read(&mut self, _: &mut [u8]) -> std::io::Result<usize> {
                Err(std::io::Error::other("gone"))
            }
        }
        assert!(split_reader(std::io::BufReader::new(Failing)).is_none());
    }

    /// The committed packing files (the study's twelve and the three disk-mass ones) take the
    /// fast path and read as the TOML parser reads them.
    #[test]
    fn committed_packing_files_take_the_fast_path() {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let mut read = 0;
        for dir in ["packings", "packings-disk"] {
            for entry in std::fs::read_dir(root.join(dir)).expect("a packing directory") {
                let path = entry.expect("an entry").path();
                if path.extension().is_some_and(|e| e == "toml") {
                    let text = std::fs::read_to_string(&path).expect("a packing file");
                    assert!(agree(&text), "{}", path.display());
                    read += 1;
                }
            }
        }
        assert_eq!(read, 15);
    }

    /// [`super::lex`] as first written, by its grammar's parts: the definition the one-pass
    /// reader must agree with.
    fn lex_by_parts(s: &str) -> Option<(f64, bool)> {
        use super::{digits, plain_integer};
        let unsigned = s.strip_prefix(['+', '-']).unwrap_or(s);
        let (mantissa, exponent) = match unsigned.find(['e', 'E']) {
            Some(k) => (&unsigned[..k], Some(&unsigned[k + 1..])),
            None => (unsigned, None),
        };
        let (int, frac) = match mantissa.split_once('.') {
            Some((int, frac)) => (int, Some(frac)),
            None => (mantissa, None),
        };
        let exponent_ok = exponent.is_none_or(|e| digits(e.strip_prefix(['+', '-']).unwrap_or(e)));
        if !plain_integer(int) || !frac.is_none_or(digits) || !exponent_ok {
            return None;
        }
        let float = frac.is_some() || exponent.is_some();
        if !float && int.len() > 15 {
            return None;
        }
        Some((s.parse().ok()?, float))
    }

    /// The one-pass reader takes exactly the strings of the grammar, with the same values.
    #[test]
    fn lex_takes_the_grammar_and_nothing_else() {
        for s in [
            "0",
            "-0",
            "+1",
            "1.5",
            "1e5",
            "1E-05",
            "2.5e+3",
            "123456789012345",
            "1e400",
            "",
            "+",
            "-",
            ".",
            ".5",
            "5.",
            "01",
            "00.5",
            "1e",
            "1e+",
            "e5",
            "1.2.3",
            "1e5.0",
            "+-1",
            "1_0",
            "inf",
            "nan",
            "0x1",
            "1234567890123456",
            "1.0 ",
            "١",
        ] {
            assert_eq!(super::lex(s), lex_by_parts(s), "{s:?}");
        }
    }

    proptest! {
        /// Random strings of the grammar's characters: the one-pass reader and the
        /// definition agree on every one.
        #[test]
        fn lex_agrees_with_its_definition(s in "[-+0-9.eE_ x]{0,12}") {
            prop_assert_eq!(super::lex(&s), lex_by_parts(&s));
        }

        /// Any finite values in the writer's `{:?}` form read to the same bits on both paths.
        #[test]
        fn written_values_read_back_to_the_same_bits(
            bits in proptest::collection::vec(any::<u64>(), 5),
            i in 0usize..1_000_000,
        ) {
            let v: Vec<f64> = bits
                .iter()
                .map(|&b| f64::from_bits(b))
                .map(|x| if x.is_finite() { x } else { 0.5 })
                .collect();
            let text = standard(&format!("{:?}", v[0]), "")
                .replace("vy = -1.5e-5", &format!("vy = {:?}", v[1]))
                .replace("f_n = -0.5", &format!("f_n = {:?}", v[2]))
                .replace("n = [1.0, -0.0]", &format!("n = [{:?}, {:?}]", v[3], v[4]))
                .replace("i = 2\n", &format!("i = {i}\n"));
            prop_assert!(agree(&text));
        }
    }
}
