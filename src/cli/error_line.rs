//! One line for an error and its causes, each thing said once: a cause that repeats
//! what was already said (a library error that prints its source, a context that names
//! the path the error names too) is not said again.

/// `error` and its chain of causes joined by `: `, without the repeats (see the module).
pub fn error_line(error: &anyhow::Error) -> String {
    join_causes(error.chain().map(ToString::to_string))
}

/// The messages of a cause chain, outermost first, joined without repeats: a message
/// already contained in what was said is dropped; a message that starts with the end of
/// what was said (`reading P` then `P: cannot read`) continues after that part.
pub fn join_causes(messages: impl IntoIterator<Item = String>) -> String {
    let mut line = String::new();
    for message in messages {
        let message = message.trim();
        if message.is_empty() || line.contains(message) {
            continue;
        }
        if line.is_empty() {
            line.push_str(message);
            continue;
        }
        let rest = overlap(&line, message).map_or(message, |n| {
            message[n..].trim_start_matches(':').trim_start()
        });
        if !rest.is_empty() {
            line.push_str(": ");
            line.push_str(rest);
        }
    }
    line
}

/// Length of the longest prefix of `next` (ending before a `:`) that `said` ends with.
fn overlap(said: &str, next: &str) -> Option<usize> {
    next.rmatch_indices(':')
        .map(|(i, _)| i)
        .find(|&i| i > 0 && said.ends_with(&next[..i]))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn says_the_path_and_the_cause_once() {
        let io = "No such file or directory (os error 2)";
        let line = join_causes([
            "reading data/nope.mat".to_string(),
            format!("data/nope.mat: cannot read the file: {io}"),
            io.to_string(),
        ]);
        assert_eq!(
            line,
            format!("reading data/nope.mat: cannot read the file: {io}")
        );
        let line = join_causes([
            format!("cannot read parameter file p/monitr.yaml: {io}"),
            io.to_string(),
        ]);
        assert_eq!(
            line,
            format!("cannot read parameter file p/monitr.yaml: {io}")
        );
        // distinct causes are all kept
        let line = join_causes(["a failed".to_string(), "b: c".to_string()]);
        assert_eq!(line, "a failed: b: c");
    }

    #[test]
    fn an_anyhow_chain_with_a_source_in_its_message() {
        let io = std::io::Error::new(std::io::ErrorKind::NotFound, "gone");
        let e = anyhow::Error::new(io).context("x.csv: cannot read the file: gone");
        let e = e.context("reading x.csv");
        assert_eq!(error_line(&e), "reading x.csv: cannot read the file: gone");
    }
}
