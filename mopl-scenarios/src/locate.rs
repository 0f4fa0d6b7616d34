//! Positions in RON text: a tolerant outline of the file's nesting (which field or list item
//! covers which bytes), used only to report errors: from a spec path such as
//! `objects[2].shape.radius` to a line and column, and from a byte offset back to a spec path.
//!
//! ron 0.12 reports positions but no paths, and has no spans for arbitrary fields; this outline
//! fills both gaps. It never decides whether a file is valid (ron does), so it accepts anything
//! and stops quietly where the text is broken.

use ron::error::Position;

/// One step of a spec path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) enum Step {
    /// A named field: `shape`.
    Field(String),
    /// The n-th item of a list or tuple: `[2]`.
    Index(usize),
}

/// A value in the text and the values nested in it.
#[derive(Debug, Default)]
struct Node {
    /// Where the entry starts (its field name, if any).
    entry: usize,
    /// Where the value starts.
    start: usize,
    /// One past its last byte.
    end: usize,
    /// `Some(x)`: looked through, so that paths read the same with or without `Some`.
    transparent: bool,
    kids: Vec<(Step, Node)>,
}

/// The outline of one RON text.
pub(crate) struct Outline {
    root: Node,
}

impl Outline {
    /// Outlines `text`.
    pub(crate) fn new(text: &str) -> Outline {
        let mut s = Scan {
            s: text.as_bytes(),
            i: 0,
        };
        s.skip_attributes();
        let root = s.value();
        Outline { root }
    }

    /// Byte offset of the value at `path` (or of the deepest part of it present in the text:
    /// a field left out of the file is reported where its parent is).
    pub(crate) fn offset_of(&self, path: &str) -> usize {
        let mut node = &self.root;
        for step in parse_path(path) {
            node = look_through(node);
            match node.kids.iter().find(|(k, _)| *k == step) {
                Some((_, kid)) => node = kid,
                None => break,
            }
        }
        look_through(node).start
    }

    /// The spec path of the innermost entry covering byte `offset` ("" for the top level).
    pub(crate) fn path_at(&self, offset: usize) -> String {
        let mut path = String::new();
        let mut node = &self.root;
        loop {
            let kid = look_through(node)
                .kids
                .iter()
                .find(|(_, k)| k.entry <= offset && offset < k.end.max(k.entry + 1));
            let Some((step, kid)) = kid else { break };
            match step {
                Step::Field(f) if path.is_empty() => path.push_str(f),
                Step::Field(f) => {
                    path.push('.');
                    path.push_str(f);
                }
                Step::Index(i) => path.push_str(&format!("[{i}]")),
            }
            node = kid;
        }
        path
    }
}

fn look_through(mut n: &Node) -> &Node {
    while n.transparent && n.kids.len() == 1 {
        n = &n.kids[0].1;
    }
    n
}

/// `objects[2].shape.radius` → steps; an empty path or `Scenario` is the top level.
pub(crate) fn parse_path(path: &str) -> Vec<Step> {
    let mut steps = Vec::new();
    for part in path.split('.').filter(|p| !p.is_empty()) {
        let (name, rest) = part.split_at(part.find('[').unwrap_or(part.len()));
        if !name.is_empty() {
            steps.push(Step::Field(name.to_string()));
        }
        for idx in rest.split(['[', ']']).filter(|p| !p.is_empty()) {
            if let Ok(i) = idx.parse() {
                steps.push(Step::Index(i));
            }
        }
    }
    steps
}

/// 1-based line and column (in characters, as ron counts them) of byte `offset` of `text`.
pub(crate) fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = 1 + before.matches('\n').count();
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, 1 + before[line_start..].chars().count())
}

/// Byte offset of a ron position within `text` (clamped to the text).
pub(crate) fn offset_of_position(text: &str, p: Position) -> usize {
    let mut line_start = 0;
    for _ in 1..p.line {
        match text[line_start..].find('\n') {
            Some(i) => line_start += i + 1,
            None => return text.len(),
        }
    }
    let line = &text[line_start..];
    let within = line
        .char_indices()
        .nth(p.col.saturating_sub(1))
        .map_or(line.len(), |(i, _)| i);
    line_start + within
}

/// The offset of the first byte at or after `offset` that is not white space or a comment
/// (ron reports some errors where it began skipping white space before a value).
pub(crate) fn skip_blank(text: &str, offset: usize) -> usize {
    let mut s = Scan {
        s: text.as_bytes(),
        i: offset.min(text.len()),
    };
    s.ws();
    s.i
}

/// The start of the last string before `offset` when that string runs over a line end: a
/// string left open swallows the text up to the next quote, and ron then stumbles on what
/// follows, far from the mistake.
pub(crate) fn runaway_string(text: &str, offset: usize) -> Option<usize> {
    let mut s = Scan {
        s: text.as_bytes(),
        i: 0,
    };
    let mut last = None;
    let end = offset.min(text.len());
    while s.i < end {
        s.ws();
        match s.peek() {
            Some(b'"') => {
                let start = s.i;
                s.string();
                if s.i <= end {
                    last = Some(start..s.i);
                }
            }
            Some(b'\'') => s.string(),
            Some(_) => s.i += 1,
            None => break,
        }
    }
    last.filter(|r| text[r.clone()].contains('\n'))
        .map(|r| r.start)
}

/// The token at `offset`, shortened, for "found …" in messages.
pub(crate) fn token_at(text: &str, offset: usize) -> String {
    let mut s = Scan {
        s: text.as_bytes(),
        i: offset.min(text.len()),
    };
    let start = s.i;
    let v = s.value();
    let raw = text.get(start..v.end.max(start)).unwrap_or("").trim();
    let flat: String = raw.split_whitespace().collect::<Vec<_>>().join(" ");
    if flat.chars().count() > 40 {
        format!("{}…", flat.chars().take(40).collect::<String>())
    } else {
        flat
    }
}

struct Scan<'t> {
    s: &'t [u8],
    i: usize,
}

fn is_ident(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_' || c >= 0x80
}

impl Scan<'_> {
    fn peek(&self) -> Option<u8> {
        self.s.get(self.i).copied()
    }

    fn at(&self, lit: &str) -> bool {
        self.s[self.i..].starts_with(lit.as_bytes())
    }

    /// Skips white space and comments (block comments nest in RON).
    fn ws(&mut self) {
        loop {
            match self.peek() {
                Some(c) if c.is_ascii_whitespace() => self.i += 1,
                Some(b'/') if self.at("//") => {
                    while !matches!(self.peek(), None | Some(b'\n')) {
                        self.i += 1;
                    }
                }
                Some(b'/') if self.at("/*") => {
                    let mut depth = 0;
                    while self.i < self.s.len() {
                        if self.at("/*") {
                            depth += 1;
                            self.i += 2;
                        } else if self.at("*/") {
                            depth -= 1;
                            self.i += 2;
                            if depth == 0 {
                                break;
                            }
                        } else {
                            self.i += 1;
                        }
                    }
                }
                _ => return,
            }
        }
    }

    /// Skips `#![enable(...)]` lines at the top of a file.
    fn skip_attributes(&mut self) {
        self.ws();
        while self.at("#!") {
            while !matches!(self.peek(), None | Some(b'\n')) {
                self.i += 1;
            }
            self.ws();
        }
    }

    fn ident(&mut self) -> Option<&str> {
        let start = self.i;
        if self.at("r#") && self.s.get(self.i + 2).is_some_and(|c| is_ident(*c)) {
            self.i += 2;
        }
        while self.peek().is_some_and(is_ident) {
            self.i += 1;
        }
        std::str::from_utf8(&self.s[start..self.i])
            .ok()
            .filter(|s| !s.is_empty())
    }

    fn string(&mut self) {
        let quote = self.s[self.i];
        self.i += 1;
        while let Some(c) = self.peek() {
            self.i += 1;
            if c == b'\\' {
                self.i += 1;
            } else if c == quote {
                return;
            }
        }
    }

    fn raw_string(&mut self) {
        self.i += 1; // r
        let hashes = self.s[self.i..].iter().take_while(|c| **c == b'#').count();
        self.i += hashes + 1;
        let close: Vec<u8> = std::iter::once(b'"')
            .chain(std::iter::repeat_n(b'#', hashes))
            .collect();
        while self.i < self.s.len() && !self.s[self.i..].starts_with(&close) {
            self.i += 1;
        }
        self.i = (self.i + close.len()).min(self.s.len());
    }

    /// One value and everything nested in it.
    fn value(&mut self) -> Node {
        self.ws();
        let mut node = Node {
            entry: self.i,
            start: self.i,
            ..Node::default()
        };
        match self.peek() {
            None => {}
            Some(b'"' | b'\'') => self.string(),
            Some(b'r') if self.at("r\"") || self.at("r#\"") || self.at("r##") => self.raw_string(),
            Some(b'(' | b'[' | b'{') => self.group(&mut node),
            Some(c) if is_ident(c) || c == b'-' || c == b'+' || c == b'.' => {
                let name = self.ident_or_number();
                let after = self.i;
                self.ws();
                if self.peek() == Some(b'(') {
                    node.transparent = name == "Some";
                    self.group(&mut node);
                } else {
                    self.i = after;
                }
            }
            // Not a value: step over one byte so that callers always make progress.
            Some(_) => self.i += 1,
        }
        node.end = self.i;
        node
    }

    fn ident_or_number(&mut self) -> String {
        let start = self.i;
        while self
            .peek()
            .is_some_and(|c| is_ident(c) || matches!(c, b'-' | b'+' | b'.' | b'#'))
        {
            self.i += 1;
        }
        String::from_utf8_lossy(&self.s[start..self.i]).into_owned()
    }

    /// `( … )`, `[ … ]` or `{ … }`: named entries or positional items.
    fn group(&mut self, node: &mut Node) {
        let close = match self.s[self.i] {
            b'(' => b')',
            b'[' => b']',
            _ => b'}',
        };
        self.i += 1;
        let mut index = 0;
        loop {
            self.ws();
            match self.peek() {
                None => return,
                Some(c) if c == close => {
                    self.i += 1;
                    return;
                }
                _ => {}
            }
            let entry = self.i;
            let step = match self.field_name() {
                Some(name) => Step::Field(name),
                None => {
                    index += 1;
                    Step::Index(index - 1)
                }
            };
            let mut kid = self.value();
            kid.entry = entry;
            if close == b'}' {
                // A map: `key: value`; the key was the value just read.
                self.ws();
                if self.peek() == Some(b':') {
                    self.i += 1;
                    let v = self.value();
                    kid.end = v.end;
                    kid.kids = vec![(Step::Index(0), v)];
                    kid.transparent = true;
                }
            }
            let stuck = kid.end == entry;
            node.kids.push((step, kid));
            self.ws();
            match self.peek() {
                Some(b',') => self.i += 1,
                Some(c) if c == close => {}
                // Broken text: the rest belongs to this group.
                _ if stuck || self.peek().is_none() => {
                    self.i = self.s.len();
                    return;
                }
                _ => {}
            }
        }
    }

    /// `name:` at the cursor (consumed), or nothing (cursor unchanged).
    fn field_name(&mut self) -> Option<String> {
        let start = self.i;
        let name = self.ident().map(str::to_owned);
        if let Some(name) = name {
            self.ws();
            if self.peek() == Some(b':') && !self.at("::") {
                self.i += 1;
                return Some(name.trim_start_matches("r#").to_string());
            }
        }
        self.i = start;
        None
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn a_string_left_open_is_found_where_it_starts() {
        let open = "(a: \"x,\n b: \"y\")";
        let y = open.find('y').unwrap();
        assert_eq!(runaway_string(open, y), Some(4));
        // Closed strings on one line each, and quotes in comments, are not.
        let fine = "(a: \"x\", // a \"quote\n b: z w)";
        assert_eq!(runaway_string(fine, fine.find('w').unwrap()), None);
        assert_eq!(runaway_string("", 0), None);
    }

    use super::*;

    const TEXT: &str = "Scenario(\n  name: \"x\", // comment (\n  objects: [\n    (name: \"a\", shape: Sphere(radius: 1)),\n    (name: \"b\", shape: Cylinder(radius: -2, half_height: 1), start: (1, 2, 3)),\n  ],\n  sampling_box: Some((min: (0, 0, 0))),\n)\n";

    fn at(path: &str) -> (usize, usize) {
        line_col(TEXT, Outline::new(TEXT).offset_of(path))
    }

    #[test]
    fn paths_to_positions() {
        assert_eq!(at("name"), (2, 9));
        assert_eq!(at("objects[1]"), (5, 5));
        assert_eq!(at("objects[1].shape.radius"), (5, 41));
        assert_eq!(at("objects[1].start[2]"), (5, 76));
        assert_eq!(at("sampling_box.min[1]"), (7, 32));
        // Absent parts resolve to the deepest present parent.
        assert_eq!(at("objects[0].start"), (4, 5));
        assert_eq!(at(""), (1, 1));
    }

    #[test]
    fn positions_to_paths() {
        let o = Outline::new(TEXT);
        let off = |line: usize, col: usize| offset_of_position(TEXT, Position { line, col });
        assert_eq!(o.path_at(off(5, 42)), "objects[1].shape.radius");
        assert_eq!(o.path_at(off(5, 34)), "objects[1].shape.radius");
        assert_eq!(o.path_at(off(4, 5)), "objects[0]");
        assert_eq!(o.path_at(off(4, 6)), "objects[0].name");
        assert_eq!(o.path_at(off(7, 32)), "sampling_box.min[1]");
        assert_eq!(o.path_at(off(1, 1)), "");
    }

    #[test]
    fn broken_text_is_outlined_as_far_as_it_goes() {
        let t = "(a: [1, 2, (b: 3 c: 4)";
        let o = Outline::new(t);
        assert_eq!(o.path_at(t.find('c').unwrap()), "a[2].c");
        assert_eq!(o.path_at(t.find('3').unwrap()), "a[2].b");
    }

    #[test]
    fn tokens_for_messages() {
        assert_eq!(token_at("(a: \"big\")", 4), "\"big\"");
        assert_eq!(token_at("(a: Sphere (r: 1), b: 2)", 4), "Sphere (r: 1)");
    }
}
