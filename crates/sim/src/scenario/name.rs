//! Scenario names: labels that also name result files and folders.

use crate::error::SimError;
use crate::values::bad;

/// Longest scenario name, in characters.
pub const MAX_NAME_LEN: usize = 64;

/// A scenario name is a label that also names the result files and folder (`<name>.csv`,
/// `out/simulate/<name>`): 1 to [`MAX_NAME_LEN`] characters among `A–Z a–z 0–9 . _ -`, starting
/// with a letter or digit. So it can never be a path (`/abs`, `../x`, `a/b`) or empty.
pub fn check_name(name: &str) -> Result<(), SimError> {
    let shown = || {
        let mut s: String = name.chars().take(MAX_NAME_LEN).collect();
        if name.chars().count() > MAX_NAME_LEN {
            s.push('…');
        }
        format!("{s:?}")
    };
    let allowed = |c: char| c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-');
    let reason = if name.is_empty() {
        "is empty".to_string()
    } else if name.chars().count() > MAX_NAME_LEN {
        format!("is longer than {MAX_NAME_LEN} characters")
    } else if let Some(c) = name.chars().find(|c| !allowed(*c)) {
        format!("contains {c:?}")
    } else if !name.starts_with(|c: char| c.is_ascii_alphanumeric()) {
        "does not start with a letter or digit".to_string()
    } else {
        return Ok(());
    };
    Err(bad(
        "name",
        format!(
            "{} {reason}; a name is 1 to {MAX_NAME_LEN} letters, digits, '.', '_' or '-', starting with a letter or digit (it names the result files)",
            shown()
        ),
    ))
}

/// A valid name made from any text (a file stem): other characters become '-'.
pub fn name_from(text: &str) -> String {
    let mut s: String = text
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-') {
                c
            } else {
                '-'
            }
        })
        .take(MAX_NAME_LEN)
        .collect();
    if !s.starts_with(|c: char| c.is_ascii_alphanumeric()) {
        s.insert(0, 's');
        s.truncate(MAX_NAME_LEN);
    }
    s
}
