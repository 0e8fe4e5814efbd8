//! Quoting text from a file in an error without quoting the file: a parser's message may
//! hold a whole attribute or text node, and a hostile file makes that gigabytes.

use std::borrow::Cow;

/// Characters of a file an error message quotes at most.
pub const EXCERPT_CHARS: usize = 240;

/// `text` if it has at most `max_chars` characters, else its first `max_chars` characters
/// and how much was left out.
pub fn excerpt(text: &str, max_chars: usize) -> Cow<'_, str> {
    match text.char_indices().nth(max_chars) {
        None => Cow::Borrowed(text),
        Some((end, _)) => Cow::Owned(format!(
            "{}... ({} more bytes left out)",
            &text[..end],
            text.len() - end
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn long_text_is_cut_at_a_character_boundary() {
        assert_eq!(excerpt("short", 10), "short");
        assert_eq!(excerpt("äöü-long", 3), "äöü... (5 more bytes left out)");
        let huge = "x".repeat(1 << 20);
        let cut = excerpt(&huge, EXCERPT_CHARS);
        assert_eq!(
            cut,
            format!(
                "{}... (1048336 more bytes left out)",
                "x".repeat(EXCERPT_CHARS)
            )
        );
    }
}
