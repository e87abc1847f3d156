//! The launcher each indentation of a study is started through (`launcher = "mpirun -np 4"`
//! in the study file, or `csh-dem study --launcher WORDS`): a command prefix, its words split
//! as a POSIX shell splits them (blanks separate; '...' and "..." quote; a backslash escapes
//! the next character), but no shell is run. So shell syntax that would need one (pipes,
//! redirections, `;`, `&`, `$VAR`, backquotes, parentheses) is refused unquoted rather than
//! passed on as a literal word.

use std::path::Path;

/// Characters that mean something only to a shell.
const SHELL_SYNTAX: &str = "|&;<>()$`";

/// The words of `text`, as a shell would split them; an error says what is wrong.
pub fn split(text: &str) -> Result<Vec<String>, String> {
    let mut words = Vec::new();
    let mut word: Option<String> = None;
    let mut chars = text.chars();
    while let Some(c) = chars.next() {
        match c {
            ' ' | '\t' | '\n' => words.extend(word.take()),
            '\'' => {
                let w = word.get_or_insert_with(String::new);
                loop {
                    match chars.next() {
                        Some('\'') => break,
                        Some(q) => w.push(q),
                        None => return Err("a ' quote is not closed".into()),
                    }
                }
            }
            '"' => {
                let w = word.get_or_insert_with(String::new);
                loop {
                    match chars.next() {
                        Some('"') => break,
                        // inside double quotes a backslash escapes only these
                        Some('\\') => match chars.next() {
                            Some(e) if "\"\\$`".contains(e) => w.push(e),
                            Some(e) => {
                                w.push('\\');
                                w.push(e);
                            }
                            None => return Err("a \" quote is not closed".into()),
                        },
                        Some(q) if "$`".contains(q) => {
                            return Err(format!(
                                "'{q}' inside \"...\" asks a shell to expand it, and the \
                                 launcher is not run by a shell: write the value itself"
                            ))
                        }
                        Some(q) => w.push(q),
                        None => return Err("a \" quote is not closed".into()),
                    }
                }
            }
            '\\' => match chars.next() {
                Some(e) => word.get_or_insert_with(String::new).push(e),
                None => return Err("it ends with a lone backslash".into()),
            },
            c if SHELL_SYNTAX.contains(c) => {
                return Err(format!(
                    "'{c}' is shell syntax, and the launcher is not run by a shell: give only \
                     the command and its arguments (quote the character to pass it on)"
                ))
            }
            c => word.get_or_insert_with(String::new).push(c),
        }
    }
    words.extend(word);
    if words.is_empty() {
        return Err(
            "it has no words: give a command (e.g. \"mpirun -np 4\") or leave it out".into(),
        );
    }
    Ok(words)
}

/// `word` quoted for a POSIX shell script (left bare when it has nothing a shell would read).
pub fn quote(word: &str) -> String {
    let plain = |c: char| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c);
    if !word.is_empty() && word.chars().all(plain) {
        word.to_string()
    } else {
        format!("'{}'", word.replace('\'', "'\\''"))
    }
}

/// An error unless the launcher's program can be started: a path to a file, or a name found
/// on PATH.
pub fn check_program(words: &[String]) -> Result<(), String> {
    let program = &words[0];
    let found = if program.contains('/') {
        Path::new(program).is_file()
    } else {
        std::env::var_os("PATH")
            .is_some_and(|p| std::env::split_paths(&p).any(|d| d.join(program).is_file()))
    };
    if found {
        Ok(())
    } else {
        Err(format!(
            "cannot find its program '{program}' ({})",
            if program.contains('/') {
                "no such file"
            } else {
                "not on PATH"
            }
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_split_as_a_shell_splits_them() {
        let w = |s: &str| split(s).unwrap();
        assert_eq!(w("mpirun -np 4"), ["mpirun", "-np", "4"]);
        assert_eq!(w("  srun\t-n 4 \n"), ["srun", "-n", "4"]);
        assert_eq!(
            w(r#"env 'A B'=1 "x\"y" a\ b "" '' c"d"'e'"#),
            ["env", "A B=1", "x\"y", "a b", "", "", "cde"]
        );
        assert_eq!(w(r#""a\nb" 'a\b' '|' "&;""#), ["a\\nb", "a\\b", "|", "&;"]);
    }

    #[test]
    fn shell_syntax_and_broken_quotes_are_errors() {
        let e = |s: &str| split(s).unwrap_err();
        assert!(e("mpirun -np 4 | tee log").contains("'|' is shell syntax"));
        assert!(e("srun -n $N").contains("'$' is shell syntax"));
        assert!(e("srun \"-n $N\"").contains("asks a shell to expand"));
        assert!(e("mpirun 'np 4").contains("' quote is not closed"));
        assert!(e("mpirun \"np 4").contains("\" quote is not closed"));
        assert!(e("mpirun \\").contains("lone backslash"));
        assert!(e("  ").contains("no words"));
        assert!(e("a > b").contains("'>'"));
    }

    #[test]
    fn quoted_words_split_back_to_themselves() {
        let words = ["mpirun", "a b", "it's", "", "x=$HOME", "-np", "--x=1,2"];
        let line: Vec<String> = words.iter().map(|w| quote(w)).collect();
        assert_eq!(line[0], "mpirun");
        assert_eq!(line[6], "--x=1,2");
        assert_eq!(line[2], "'it'\\''s'");
        // $ stays inside single quotes, where split takes it literally
        assert_eq!(split(&line.join(" ")).unwrap(), words);
    }

    #[test]
    fn the_program_must_exist() {
        assert!(check_program(&["sh".into()]).is_ok());
        let e = check_program(&["no-such-launcher-csh".into()]).unwrap_err();
        assert!(
            e.contains("'no-such-launcher-csh'") && e.contains("not on PATH"),
            "{e}"
        );
        let e = check_program(&["/no/such/mpirun".into()]).unwrap_err();
        assert!(e.contains("no such file"), "{e}");
    }
}
