//! The shapes of the matrices and vectors of a problem, checked in one pass over its text
//! before the TOML parser builds its tree: a row, matrix or vector with more entries than the
//! largest dimension of a system ([`crate::limits::MAX_SYSTEM_DIM`]) is refused as soon as the
//! entry beyond the limit is reached. The TOML parser keeps some fifty bytes of tree for every
//! byte of an array of numbers, so that a one-row "matrix" filling the size limit of a file
//! would otherwise take most of a gigabyte before its shape could be seen; this pass takes
//! memory only for the names of the arrays open at once.
//!
//! The pass reads just enough of TOML to know which field an array belongs to: table headers,
//! dotted and quoted keys, inline tables, strings of the four kinds and comments. On text that
//! is not valid TOML it stops without a verdict and leaves the error to the parser, so it never
//! refuses a valid file that the loader would accept.

use super::ProblemError;

/// The fields whose arrays (and the arrays inside them) are matrices, lists of matrices or
/// vectors of at most [`crate::limits::MAX_SYSTEM_DIM`] entries, as dotted names without
/// indices (`satellite.masses.position` is the position of every point mass).
const BOUNDED: &[&str] = &[
    "chain.C",
    "chain.F",
    "chain.B",
    "top.J",
    "top.Omega",
    "top.P",
    "top.g",
    "satellite.J",
    "satellite.omega",
    "satellite.masses.position",
    "potential.U",
    "potential.U_imag",
    "potential.table.U",
    "kdv.V",
    "kdv.V_imag",
    "kdv.C",
];

/// The lists among them whose own length the size of the file bounds (the samples of a
/// tabulated potential); the matrices they hold are bounded.
const LISTS: &[&str] = &["potential.table.U"];

/// Deeper nesting than any field of a problem has: the pass stops there (the parser refuses
/// or reads it).
const MAX_DEPTH: usize = 64;

/// An array or an inline table being read, with the name of the field it is.
enum Frame {
    Array {
        name: String,
        /// Entries so far.
        count: usize,
        /// After `[` or `,`: the next value is a new entry.
        expecting: bool,
        bounded: bool,
    },
    Inline {
        name: String,
        /// After `{` or `,`: a key comes next.
        expect_key: bool,
    },
}

/// Why the pass stopped early.
enum Stop {
    /// Text the pass does not follow (not valid TOML): the parser will say what is wrong.
    Unread,
    /// An array beyond the limit.
    Refused(ProblemError),
}

/// Check the shapes of the arrays of the matrix and vector fields of a problem text.
pub(super) fn check(text: &str) -> Result<(), ProblemError> {
    let mut scan = Scan {
        text,
        s: text.as_bytes(),
        i: 0,
    };
    match scan.document() {
        Err(Stop::Refused(e)) => Err(e),
        Ok(()) | Err(Stop::Unread) => Ok(()),
    }
}

/// Whether arrays of the field `name` (dotted, with 1-based indices such as `chain.C[1]`) are
/// bounded.
fn bounded(name: &str) -> bool {
    let mut base = String::with_capacity(name.len());
    let mut depth = 0usize;
    for c in name.chars() {
        match c {
            '[' => depth += 1,
            ']' => depth = depth.saturating_sub(1),
            _ if depth == 0 => base.push(c),
            _ => {}
        }
    }
    BOUNDED.contains(&base.as_str()) && !LISTS.contains(&name)
}

fn join(a: &str, b: &str) -> String {
    if a.is_empty() {
        b.to_string()
    } else {
        format!("{a}.{b}")
    }
}

struct Scan<'a> {
    text: &'a str,
    s: &'a [u8],
    i: usize,
}

impl Scan<'_> {
    fn peek(&self) -> Option<u8> {
        self.s.get(self.i).copied()
    }

    fn starts(&self, pat: &[u8]) -> bool {
        self.s[self.i.min(self.s.len())..].starts_with(pat)
    }

    /// Spaces and tabs.
    fn blanks(&mut self) {
        while matches!(self.peek(), Some(b' ' | b'\t')) {
            self.i += 1;
        }
    }

    /// A comment, if one starts here, up to the end of its line.
    fn comment(&mut self) {
        if self.peek() == Some(b'#') {
            while !matches!(self.peek(), None | Some(b'\n')) {
                self.i += 1;
            }
        }
    }

    /// Blanks, line ends and comments.
    fn space(&mut self) {
        loop {
            self.blanks();
            match self.peek() {
                Some(b'#') => self.comment(),
                Some(b'\n' | b'\r') => self.i += 1,
                _ => return,
            }
        }
    }

    /// The end of a line after a header or a key/value pair: blanks and a comment.
    fn line_end(&mut self) -> Result<(), Stop> {
        self.blanks();
        self.comment();
        match self.peek() {
            None | Some(b'\n') => Ok(()),
            Some(b'\r') if self.s.get(self.i + 1) == Some(&b'\n') => Ok(()),
            _ => Err(Stop::Unread),
        }
    }

    fn document(&mut self) -> Result<(), Stop> {
        let mut header = String::new();
        // the arrays of tables (`[[name]]`) seen, with their number of tables so far
        let mut tables: Vec<(String, usize)> = Vec::new();
        loop {
            self.space();
            match self.peek() {
                None => return Ok(()),
                Some(b'[') => {
                    let aot = self.starts(b"[[");
                    self.i += if aot { 2 } else { 1 };
                    self.blanks();
                    header = self.key()?;
                    self.blanks();
                    let close: &[u8] = if aot { b"]]" } else { b"]" };
                    if !self.starts(close) {
                        return Err(Stop::Unread);
                    }
                    self.i += close.len();
                    if aot {
                        // the k-th table of an array of tables is `name[k]`
                        let k = match tables.iter_mut().find(|(n, _)| *n == header) {
                            Some((_, k)) => {
                                *k += 1;
                                *k
                            }
                            None => {
                                tables.push((header.clone(), 1));
                                1
                            }
                        };
                        header = format!("{header}[{k}]");
                    }
                }
                Some(_) => {
                    let key = self.key()?;
                    self.blanks();
                    if self.peek() != Some(b'=') {
                        return Err(Stop::Unread);
                    }
                    self.i += 1;
                    self.value(join(&header, &key))?;
                }
            }
            self.line_end()?;
        }
    }

    /// A dotted key (`a.b`, `"a b".c`, `'x'`), as its parts joined with dots.
    fn key(&mut self) -> Result<String, Stop> {
        let mut out = String::new();
        loop {
            self.blanks();
            let part = match self.peek() {
                Some(q @ (b'"' | b'\'')) => {
                    let start = self.i + 1;
                    self.string()?;
                    if self.s[start - 1..self.i].starts_with(&[q, q, q]) {
                        return Err(Stop::Unread); // a key is a one-line string
                    }
                    // quotes and escapes are kept: the name is for messages only
                    &self.text[start..self.i - 1]
                }
                _ => {
                    let start = self.i;
                    while let Some(c) = self.peek() {
                        if c.is_ascii_alphanumeric() || c == b'_' || c == b'-' || c >= 0x80 {
                            self.i += 1;
                        } else {
                            break;
                        }
                    }
                    if self.i == start {
                        return Err(Stop::Unread);
                    }
                    &self.text[start..self.i]
                }
            };
            if !out.is_empty() {
                out.push('.');
            }
            out.push_str(part);
            self.blanks();
            if self.peek() == Some(b'.') {
                self.i += 1;
            } else {
                return Ok(out);
            }
        }
    }

    /// A string of one of the four kinds, from its opening quote past its closing one.
    fn string(&mut self) -> Result<(), Stop> {
        let q = self.s[self.i];
        let escapes = q == b'"';
        if self.starts(&[q, q, q]) {
            // multi-line: ends at the first unescaped triple quote, which up to two more
            // quotes of the content may precede
            self.i += 3;
            loop {
                match self.peek() {
                    None => return Err(Stop::Unread),
                    Some(b'\\') if escapes => self.i += 2,
                    Some(c) if c == q && self.starts(&[q, q, q]) => {
                        self.i += 3;
                        for _ in 0..2 {
                            if self.peek() == Some(q) {
                                self.i += 1;
                            }
                        }
                        return Ok(());
                    }
                    Some(_) => self.i += 1,
                }
            }
        }
        self.i += 1;
        loop {
            match self.peek() {
                None | Some(b'\n') => return Err(Stop::Unread),
                Some(b'\\') if escapes => self.i += 2,
                Some(c) if c == q => {
                    self.i += 1;
                    return Ok(());
                }
                Some(_) => self.i += 1,
            }
        }
    }

    /// The value of the field `name`, with the arrays and inline tables inside it.
    ///
    /// The first array beyond the limit is refused when it closes, with its number of entries
    /// (counting them takes no memory).
    fn value(&mut self, name: String) -> Result<(), Stop> {
        let mut stack: Vec<Frame> = Vec::new();
        // the depth of the array beyond the limit and where its entry beyond the limit starts
        let mut over: Option<(usize, usize)> = None;
        self.blanks();
        self.start(name, &mut stack)?;
        while !stack.is_empty() {
            self.space();
            let Some(c) = self.peek() else {
                return Err(match over {
                    Some((d, at)) => match &stack[d] {
                        Frame::Array { name, count, .. } => self.too_long(name, *count, at, false),
                        Frame::Inline { .. } => Stop::Unread,
                    },
                    None => Stop::Unread,
                });
            };
            let depth = stack.len() - 1;
            match &mut stack[depth] {
                Frame::Array {
                    name,
                    count,
                    expecting,
                    bounded,
                } => match c {
                    b']' => {
                        self.i += 1;
                        if let Some((_, at)) = over.filter(|(d, _)| *d == depth) {
                            return Err(self.too_long(name, *count, at, true));
                        }
                        stack.pop();
                    }
                    b',' if !*expecting => {
                        *expecting = true;
                        self.i += 1;
                    }
                    _ if *expecting => {
                        *count += 1;
                        *expecting = false;
                        if *bounded && *count > crate::limits::MAX_SYSTEM_DIM && over.is_none() {
                            over = Some((depth, self.i));
                        }
                        // (only counted, without names, inside an array beyond the limit)
                        let child = if matches!(c, b'[' | b'{') && over.is_none() {
                            format!("{name}[{count}]")
                        } else {
                            String::new()
                        };
                        self.start(child, &mut stack)?;
                    }
                    _ => return Err(Stop::Unread),
                },
                Frame::Inline { name, expect_key } => match c {
                    b'}' => {
                        self.i += 1;
                        stack.pop();
                    }
                    b',' if !*expect_key => {
                        *expect_key = true;
                        self.i += 1;
                    }
                    _ if *expect_key => {
                        *expect_key = false;
                        let child = join(name, &self.key()?);
                        self.blanks();
                        if self.peek() != Some(b'=') {
                            return Err(Stop::Unread);
                        }
                        self.i += 1;
                        self.blanks();
                        self.start(child, &mut stack)?;
                    }
                    _ => return Err(Stop::Unread),
                },
            }
        }
        Ok(())
    }

    /// The start of a value here: a string or a scalar is read whole, an array or an inline
    /// table opened on the stack.
    fn start(&mut self, name: String, stack: &mut Vec<Frame>) -> Result<(), Stop> {
        match self.peek() {
            None => Err(Stop::Unread),
            Some(b'"' | b'\'') => self.string(),
            Some(b'[' | b'{') if stack.len() >= MAX_DEPTH => Err(Stop::Unread),
            Some(b'[') => {
                self.i += 1;
                stack.push(Frame::Array {
                    bounded: bounded(&name),
                    name,
                    count: 0,
                    expecting: true,
                });
                Ok(())
            }
            Some(b'{') => {
                self.i += 1;
                stack.push(Frame::Inline {
                    name,
                    expect_key: true,
                });
                Ok(())
            }
            Some(_) => {
                // a number, a boolean or a date (which may hold a space)
                let start = self.i;
                while !matches!(
                    self.peek(),
                    None | Some(b',' | b']' | b'}' | b'#' | b'\n' | b'\r' | b'[' | b'{' | b'"')
                ) {
                    self.i += 1;
                }
                if self.i == start {
                    return Err(Stop::Unread);
                }
                Ok(())
            }
        }
    }

    /// The error for the array `name` of `count` entries, whose entry beyond the limit starts at byte `at`;
    /// `closed`: the array was read to its end (otherwise the text ends or goes wrong first).
    fn too_long(&self, name: &str, count: usize, at: usize, closed: bool) -> Stop {
        let (line, col) = super::load::line_col(self.text, at);
        let d = crate::limits::MAX_SYSTEM_DIM;
        Stop::Refused(ProblemError::field(
            name,
            format!(
                "the array has {}{count} entries, more than {d} (entry {} is at line {line}, \
                 column {col}): the matrices of a problem are at most {d}×{d} and its vectors \
                 have at most {d} entries, the largest dimension of a system (a step costs \
                 d³ operations)",
                if closed { "" } else { "at least " },
                d + 1
            ),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::check;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The verdict from the parsed tree: the bounded arrays longer than the limit, with their
    /// names (1-based indices) and lengths.
    fn too_long_in_tree(v: &toml::Value, name: &str, out: &mut Vec<(String, usize)>) {
        match v {
            toml::Value::Array(a) => {
                if super::bounded(name) && a.len() > crate::limits::MAX_SYSTEM_DIM {
                    out.push((name.to_string(), a.len()));
                }
                for (k, e) in a.iter().enumerate() {
                    too_long_in_tree(e, &format!("{name}[{}]", k + 1), out);
                }
            }
            toml::Value::Table(t) => {
                for (k, e) in t {
                    too_long_in_tree(e, &super::join(name, k), out);
                }
            }
            _ => {}
        }
    }

    /// A random TOML value for the field at nesting `depth`, written in one of the forms the
    /// pass must follow: arrays over several lines with comments and trailing commas, strings
    /// of the four kinds holding brackets, quotes and `#`, inline tables, dates with a space.
    fn value(rng: &mut ChaCha8Rng, depth: usize, long: bool) -> String {
        let scalars = [
            "1",
            "-2.5e3",
            "\"1.5-0.2i\"",
            "'[x]'",
            "\"a \\\" ] # b\"",
            "\"\"\"x\n]\"\"\"\"\"",
            "'''#[\n'']'''",
            "true",
            "1979-05-27 07:32:00Z",
            "inf",
            "0x1f",
        ];
        if depth >= 3 || rng.gen_bool(0.3) {
            return scalars[rng.gen_range(0..scalars.len())].to_string();
        }
        if depth >= 1 && rng.gen_bool(0.15) {
            let v = value(rng, depth + 1, long);
            return format!("{{ m = 1, position = {v} }}");
        }
        let n = if long && rng.gen_bool(0.2) {
            rng.gen_range(30..40)
        } else {
            rng.gen_range(0..5)
        };
        let mut s = String::from("[");
        for k in 0..n {
            if rng.gen_bool(0.2) {
                s.push_str(" # a comment ] [\n");
            }
            s.push_str(&value(rng, depth + 1, long));
            if k + 1 < n || rng.gen_bool(0.3) {
                s.push_str(if rng.gen_bool(0.3) { ",\n  " } else { ", " });
            }
        }
        s.push(']');
        s
    }

    /// The pass agrees with the parsed tree on random documents that the parser reads: it
    /// refuses exactly those with a bounded array beyond the limit, and names one of them
    /// with its length.
    #[test]
    fn the_pass_agrees_with_the_parsed_tree() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let forms: &[(&str, &[&str])] = &[
            ("[chain]\n", &["C", "F", "B", "alpha", "\"F\""]),
            ("[ top ] # the top\n", &["J", "Omega", "P", "g"]),
            (
                "[potential]\n",
                &["U", "U_imag", "table.U", "table . x", "a"],
            ),
            ("[potential.table]\n", &["U", "step"]),
            ("[[satellite.masses]]\n", &["position", "m"]),
            ("[satellite]\n", &["J", "omega", "masses"]),
            ("[integrate]\n", &["x_end", "U"]),
            ("", &["chain.C", "top.P", "'potential'.\"U\"", "title"]),
        ];
        let mut refused = 0;
        let mut read = 0;
        for _ in 0..3000 {
            let (header, keys) = forms[rng.gen_range(0..forms.len())];
            let mut doc = String::from(header);
            let long = rng.gen_bool(0.5);
            let mut used = Vec::new();
            for _ in 0..rng.gen_range(1..4) {
                let k = keys[rng.gen_range(0..keys.len())];
                if used.contains(&k) {
                    continue;
                }
                used.push(k);
                doc.push_str(&format!("{k} = {}  # end\n", value(&mut rng, 0, long)));
            }
            let Ok(tree) = doc.parse::<toml::Table>() else {
                continue;
            };
            let mut expected = Vec::new();
            too_long_in_tree(&toml::Value::Table(tree), "", &mut expected);
            match check(&doc) {
                Ok(()) => {
                    assert!(expected.is_empty(), "missed {expected:?} in:\n{doc}");
                    read += 1;
                }
                Err(e) => {
                    let field = e.field.clone().unwrap();
                    // a field beyond the limit, and its number of entries
                    assert!(
                        expected
                            .iter()
                            .any(|(x, n)| *x == field
                                && e.message.contains(&format!("has {n} entries"))),
                        "refused {field} ({e}), the tree has {expected:?}, in:\n{doc}"
                    );
                    refused += 1;
                }
            }
        }
        // both verdicts occur often enough to mean something
        assert!(
            refused > 100 && read > 300,
            "{refused} refused, {read} read"
        );
    }
}
