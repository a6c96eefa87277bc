//! Helpers for the text formats: UTF-8 checking with line numbers and a whitespace
//! tokenizer that knows which line each token is on.

use super::{Failure, Parsed};

/// `bytes` as text, or a failure naming the line of the first byte that is not UTF-8.
pub(crate) fn check_utf8(bytes: &[u8]) -> Parsed<&str> {
    std::str::from_utf8(bytes).map_err(|e| {
        let good = e.valid_up_to();
        let line = line_of_offset(bytes, good);
        Failure::at(
            line,
            format!("text is not valid UTF-8 (byte offset {good})"),
        )
    })
}

/// 1-based line number of byte `offset` in `bytes`.
pub(crate) fn line_of_offset(bytes: &[u8], offset: usize) -> usize {
    let end = offset.min(bytes.len());
    1 + bytes[..end].iter().filter(|&&b| b == b'\n').count()
}

/// Splits text into whitespace-separated tokens, tracking 1-based line numbers.
pub(crate) struct Tokens<'a> {
    /// The text.
    text: &'a str,
    /// Byte offset of the next unread character.
    pos: usize,
    /// Current 1-based line.
    line: usize,
}

impl<'a> Tokens<'a> {
    /// Tokens of `text`, whose first line is line `first_line` of the file.
    pub fn new(text: &'a str, first_line: usize) -> Tokens<'a> {
        Tokens {
            text,
            pos: 0,
            line: first_line,
        }
    }

    /// Line of the last token returned (or of the current position).
    pub fn line(&self) -> usize {
        self.line
    }

    /// Skips whitespace, counting newlines.
    fn skip_space(&mut self) {
        let bytes = self.text.as_bytes();
        while let Some(&b) = bytes.get(self.pos) {
            if !b.is_ascii_whitespace() {
                break;
            }
            if b == b'\n' {
                self.line += 1;
            }
            self.pos += 1;
        }
    }

    /// The next token, or `None` at the end of the text.
    pub fn next_token(&mut self) -> Option<&'a str> {
        self.skip_space();
        let bytes = self.text.as_bytes();
        let start = self.pos;
        while bytes
            .get(self.pos)
            .is_some_and(|b| !b.is_ascii_whitespace())
        {
            self.pos += 1;
        }
        // ASCII whitespace never occurs inside a multi-byte character, so both ends are
        // character boundaries.
        (self.pos > start).then(|| &self.text[start..self.pos])
    }

    /// Skips the rest of the current line (used after `solid name`).
    pub fn skip_rest_of_line(&mut self) {
        let rest = &self.text.as_bytes()[self.pos..];
        match rest.iter().position(|&b| b == b'\n') {
            Some(i) => {
                self.pos += i + 1;
                self.line += 1;
            }
            None => self.pos = self.text.len(),
        }
    }

    /// The next token, or a failure saying that `what` was expected before the end.
    pub fn expect_token(&mut self, what: &str) -> Parsed<&'a str> {
        self.next_token().ok_or_else(|| {
            Failure::at(
                self.line,
                format!("unexpected end of file: expected {what} (file truncated?)"),
            )
        })
    }

    /// The next token parsed as a number of type `T`.
    pub fn expect_number<T: std::str::FromStr>(&mut self, what: &str) -> Parsed<T> {
        let token = self.expect_token(what)?;
        token.parse().map_err(|_| {
            Failure::at(
                self.line,
                format!("expected {what}, found '{}'", shorten(token)),
            )
        })
    }
}

/// `token` cut to a length that is reasonable in an error message.
pub(crate) fn shorten(token: &str) -> String {
    const MAX: usize = 40;
    if token.chars().count() <= MAX {
        token.to_string()
    } else {
        let head: String = token.chars().take(MAX).collect();
        format!("{head}...")
    }
}

/// The finite number `word` after keyword `keyword` on line `line`.
pub(crate) fn parse_number(word: &str, keyword: &str, line: usize) -> Parsed<f32> {
    let value: f32 = word.parse().map_err(|_| {
        Failure::at(
            line,
            format!(
                "expected a number after '{keyword}', found '{}'",
                shorten(word)
            ),
        )
    })?;
    if value.is_finite() {
        Ok(value)
    } else {
        Err(Failure::at(
            line,
            format!(
                "'{keyword}' takes finite numbers, found '{}'",
                shorten(word)
            ),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tokens_know_their_lines() {
        let mut t = Tokens::new("a b\n\n  c\r\nd", 5);
        assert_eq!(t.next_token(), Some("a"));
        assert_eq!(t.line(), 5);
        assert_eq!(t.next_token(), Some("b"));
        assert_eq!(t.next_token(), Some("c"));
        assert_eq!(t.line(), 7);
        assert_eq!(t.next_token(), Some("d"));
        assert_eq!(t.line(), 8);
        assert_eq!(t.next_token(), None);
    }

    #[test]
    fn skip_rest_of_line_moves_to_next_line() {
        let mut t = Tokens::new("solid my part\nfacet", 1);
        assert_eq!(t.next_token(), Some("solid"));
        t.skip_rest_of_line();
        assert_eq!(t.next_token(), Some("facet"));
        assert_eq!(t.line(), 2);
    }

    #[test]
    fn non_utf8_names_the_line() {
        let err = check_utf8(b"ok\nstill ok\nbad \xff here\n").unwrap_err();
        assert_eq!(err.line, Some(3));
        assert!(err.message.contains("not valid UTF-8"));
    }

    #[test]
    fn numbers_are_checked() {
        let mut t = Tokens::new("1.5 x", 1);
        assert_eq!(t.expect_number::<f32>("x").unwrap(), 1.5);
        let err = t.expect_number::<f32>("a coordinate").unwrap_err();
        assert!(err.message.contains("expected a coordinate, found 'x'"));
        let err = t.expect_number::<f32>("a coordinate").unwrap_err();
        assert!(err.message.contains("unexpected end of file"));
    }
}
