//! Whitespace-separated tokens with their 1-based line numbers, for the text formats.

/// Tokens of a text, skipping `comment`-to-end-of-line when a comment character is given.
pub struct Tokens<'a> {
    text: &'a str,
    pos: usize,
    line: usize,
    comment: Option<u8>,
}

impl<'a> Tokens<'a> {
    /// Tokens of `text`, whose first line is `first_line`.
    pub fn new(text: &'a str, first_line: usize, comment: Option<u8>) -> Self {
        Tokens {
            text,
            pos: 0,
            line: first_line,
            comment,
        }
    }

    /// The line of the last token returned (or where reading stopped).
    pub fn line(&self) -> usize {
        self.line
    }

    /// The next token and its line.
    pub fn next_token(&mut self) -> Option<(&'a str, usize)> {
        let bytes = self.text.as_bytes();
        loop {
            let b = *bytes.get(self.pos)?;
            if b == b'\n' {
                self.line += 1;
                self.pos += 1;
            } else if b.is_ascii_whitespace() {
                self.pos += 1;
            } else if Some(b) == self.comment {
                while self.pos < bytes.len() && bytes[self.pos] != b'\n' {
                    self.pos += 1;
                }
            } else {
                break;
            }
        }
        let start = self.pos;
        while self.pos < bytes.len()
            && !bytes[self.pos].is_ascii_whitespace()
            && Some(bytes[self.pos]) != self.comment
        {
            self.pos += 1;
        }
        Some((&self.text[start..self.pos], self.line))
    }
}

/// `token` as a finite number, or a message naming `what`.
pub fn finite(token: &str, what: &str) -> Result<f64, String> {
    let v: f64 = token
        .parse()
        .map_err(|_| format!("{what}: '{token}' is not a number"))?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("{what}: '{token}' is not finite"))
    }
}

/// The lines of `text` (split on `\n`, a trailing `\r` removed) with `#` comments cut
/// off and blank lines skipped, each with its 1-based number.
pub fn content_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.split('\n').enumerate().filter_map(|(i, line)| {
        let line = line.split('#').next().unwrap_or("").trim();
        (!line.is_empty()).then_some((i + 1, line))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_know_their_lines() {
        let mut t = Tokens::new("a b\n\n  c # d e\r\nf", 1, Some(b'#'));
        let all: Vec<_> = std::iter::from_fn(|| t.next_token()).collect();
        assert_eq!(all, vec![("a", 1), ("b", 1), ("c", 3), ("f", 4)]);
        assert!(finite("nan", "x").is_err());
        assert!(finite("1e999", "x").is_err());
        assert_eq!(finite("-2.5e1", "x"), Ok(-25.0));
        let lines: Vec<_> = content_lines("# c\n\nOFF\t# x\r\n1 2\n").collect();
        assert_eq!(lines, vec![(3, "OFF"), (4, "1 2")]);
    }
}
