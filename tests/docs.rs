//! The documents, checked on their source text: README.md, CONTRIBUTING.md,
//! ARCHITECTURE.md, every docs/*.md and docs/runs/*.md. Their code blocks
//! are closed, their relative links and anchors resolve, the README stays a
//! front page, and docs/cli.md has a heading for every command of the
//! binary. docs/runs/ holds exactly what scripts/refresh-docs writes, each
//! file under the header that names its commit, machine and command.

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use crate::common::binary::shgen;

/// The README's most lines: a front page, with the rest in docs/.
const README_MAX_LINES: usize = 300;

/// The folder of the figures that come from a run, and the script that
/// writes them.
const RUNS: &str = "docs/runs";
const REFRESH_DOCS: &str = "scripts/refresh-docs";

/// The fields of the header that every Markdown file of docs/runs/ opens
/// with after its title, one `- Field: value` line each, in this order.
const RUN_HEADER: [&str; 6] = ["Commit", "Date", "CPU", "Cores", "Adapter", "Command"];

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The Markdown files of a folder of the repository, sorted.
fn markdown_in(dir: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join(dir))
        .unwrap_or_else(|e| panic!("{dir}: {e}"))
        .map(|entry| entry.unwrap().path())
        .filter(|path| path.extension().is_some_and(|e| e == "md"))
        .collect();
    files.sort();
    files
}

/// README.md, CONTRIBUTING.md, ARCHITECTURE.md, docs/*.md and docs/runs/*.md.
fn documents() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = ["README.md", "CONTRIBUTING.md", "ARCHITECTURE.md"]
        .iter()
        .map(|name| root().join(name))
        .collect();
    files.extend(markdown_in("docs"));
    files.extend(markdown_in(RUNS));
    for needed in ["docs/cli.md", "docs/environment.md", "docs/math.md"] {
        assert!(files.contains(&root().join(needed)), "{needed} is missing");
    }
    files
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A fence: three or more backticks or tildes, after any indentation, and
/// what follows them on the line.
fn fence(line: &str) -> Option<(char, usize, &str)> {
    let trimmed = line.trim_start();
    let c = trimmed.chars().next().filter(|&c| c == '`' || c == '~')?;
    let length = trimmed.chars().take_while(|&x| x == c).count();
    let rest = &trimmed[length * c.len_utf8()..];
    // A backtick fence's info string holds no backtick (CommonMark).
    (length >= 3 && !(c == '`' && rest.contains('`'))).then_some((c, length, rest))
}

/// A document's lines outside fenced code blocks, numbered from 1, or the
/// line of the block that the file ends inside. A block closes only with a
/// fence of its character, at least as long, with nothing after it.
fn prose(text: &str) -> Result<Vec<(usize, &str)>, String> {
    let mut lines = Vec::new();
    let mut open: Option<(char, usize, usize)> = None;
    for (index, line) in text.lines().enumerate() {
        let number = index + 1;
        match (open, fence(line)) {
            (None, Some((c, length, _))) => open = Some((c, length, number)),
            (None, None) => lines.push((number, line)),
            (Some((c, length, _)), Some((d, closing, rest)))
                if d == c && closing >= length && rest.trim().is_empty() =>
            {
                open = None
            }
            (Some(_), _) => {}
        }
    }
    match open {
        Some((c, length, number)) => Err(format!(
            "the block opened by {} at line {number} is never closed",
            c.to_string().repeat(length)
        )),
        None => Ok(lines),
    }
}

/// `text` without its inline code spans, but for their line breaks: a run
/// of backticks up to the next run of the same length. An unmatched run is
/// literal.
fn without_code_spans(text: &str) -> String {
    let mut out = String::new();
    let mut rest = text;
    while let Some(start) = rest.find('`') {
        out += &rest[..start];
        let after = &rest[start..];
        let run = after.chars().take_while(|&c| c == '`').count();
        let body = &after[run..];
        let mut closing = None;
        let mut at = 0;
        while let Some(found) = body[at..].find('`') {
            let position = at + found;
            let length = body[position..].chars().take_while(|&c| c == '`').count();
            if length == run {
                closing = Some(position);
                break;
            }
            at = position + length;
        }
        match closing {
            Some(position) => {
                out.extend(body[..position].chars().filter(|&c| c == '\n'));
                rest = &body[position + run..];
            }
            None => {
                out += &after[..run];
                rest = body;
            }
        }
    }
    out + rest
}

/// The paragraphs outside code blocks, each with its first line's number:
/// runs of lines between blank lines and fences, so that a code span may
/// cross a line.
fn paragraphs(text: &str) -> Result<Vec<(usize, String)>, String> {
    let mut paragraphs: Vec<(usize, String)> = Vec::new();
    // The number of the paragraph's last line, while one is open.
    let mut open: Option<usize> = None;
    for (number, line) in prose(text)? {
        if line.trim().is_empty() {
            open = None;
            continue;
        }
        match paragraphs.last_mut() {
            Some((_, paragraph)) if open == Some(number - 1) => {
                *paragraph += "\n";
                *paragraph += line;
            }
            _ => paragraphs.push((number, line.to_string())),
        }
        open = Some(number);
    }
    Ok(paragraphs)
}

/// The targets of the inline links and images `[text](target)` of a
/// document's prose, outside code blocks and code spans, each with the
/// number of its line.
fn links(text: &str) -> Result<Vec<(usize, String)>, String> {
    let mut links = Vec::new();
    for (number, paragraph) in paragraphs(text)? {
        let paragraph = without_code_spans(&paragraph);
        for (at, _) in paragraph.match_indices("](") {
            let line = number + paragraph[..at].matches('\n').count();
            let target = &paragraph[at + 2..];
            let end = target.find(')').unwrap_or(target.len());
            let target = target[..end].split_whitespace().next().unwrap_or("");
            links.push((line, target.trim_matches(['<', '>']).to_string()));
        }
    }
    Ok(links)
}

/// Whether a link leaves the repository, or stays in its document.
fn is_external_or_local(target: &str) -> bool {
    ["http://", "https://", "mailto:", "#"]
        .iter()
        .any(|prefix| target.starts_with(prefix))
}

/// The headings outside code blocks: their level and their text.
fn headings(text: &str) -> Result<Vec<(usize, String)>, String> {
    Ok(prose(text)?
        .into_iter()
        .filter_map(|(_, line)| {
            let level = line.chars().take_while(|&c| c == '#').count();
            let text = line[level..].strip_prefix(' ')?;
            (1..=6)
                .contains(&level)
                .then(|| (level, text.trim().to_string()))
        })
        .collect())
}

/// The anchors GitHub gives a document's headings: the text in lower
/// case, spaces made hyphens, everything but letters, digits, hyphens and
/// underscores dropped, and a repeated anchor numbered -1, -2, ….
fn anchors(text: &str) -> Result<HashSet<String>, String> {
    let mut anchors = HashSet::new();
    for (_, heading) in headings(text)? {
        let slug: String = heading
            .to_lowercase()
            .chars()
            .filter_map(|c| match c {
                ' ' => Some('-'),
                c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
                _ => None,
            })
            .collect();
        let mut anchor = slug.clone();
        let mut repeat = 0;
        while !anchors.insert(anchor.clone()) {
            repeat += 1;
            anchor = format!("{slug}-{repeat}");
        }
    }
    Ok(anchors)
}

/// Every broken relative link of `text`, a document in `dir`: a target
/// (without its `#anchor`) that is no file or folder there.
fn broken_links(text: &str, dir: &Path) -> Result<Vec<String>, String> {
    Ok(links(text)?
        .into_iter()
        .filter(|(_, target)| !is_external_or_local(target))
        .filter(|(_, target)| {
            let file = target.split('#').next().unwrap_or("");
            !dir.join(file).exists()
        })
        .map(|(number, target)| format!("line {number}: {target}"))
        .collect())
}

/// Every anchor of `text`, a document at `path`, that names no heading:
/// a bare `#anchor`, or one into a Markdown file of the repository.
fn broken_anchors(text: &str, path: &Path) -> Result<Vec<String>, String> {
    let mut broken = Vec::new();
    for (number, target) in links(text)? {
        let Some((file, anchor)) = target.split_once('#') else {
            continue;
        };
        if target.starts_with("http://") || target.starts_with("https://") {
            continue;
        }
        let document = if file.is_empty() {
            path.to_path_buf()
        } else {
            path.parent().unwrap().join(file)
        };
        if document.extension().is_none_or(|e| e != "md") || !document.exists() {
            continue;
        }
        if !anchors(&read(&document))?.contains(anchor) {
            broken.push(format!("line {number}: {target}"));
        }
    }
    Ok(broken)
}

/// The files that scripts/refresh-docs writes into docs/runs/: the names of
/// its `runs=(` array, one a line up to the closing `)`.
fn refresh_docs_files(script: &str) -> Result<Vec<String>, String> {
    let mut lines = script.lines().skip_while(|line| line.trim() != "runs=(");
    if lines.next().is_none() {
        return Err(format!("{REFRESH_DOCS} has no `runs=(` line"));
    }
    let mut files = Vec::new();
    for line in lines {
        let name = line.trim();
        if name == ")" {
            return Ok(files);
        }
        if name.is_empty() || name.starts_with('#') {
            continue;
        }
        if name.contains(char::is_whitespace) || name.contains('/') {
            return Err(format!("{REFRESH_DOCS}: `{name}` is not one file name"));
        }
        files.push(name.to_string());
    }
    Err(format!("{REFRESH_DOCS}: its `runs=(` is never closed"))
}

/// What is wrong with the header of a file of docs/runs/: a `# ` title,
/// a blank line, then each field of `RUN_HEADER` in order, none empty, the
/// commit a short hash (with `-dirty` when the tree had changes) and the
/// cores a count.
fn run_header_problems(text: &str) -> Vec<String> {
    let mut lines = text.lines();
    let mut problems = Vec::new();
    if !lines.next().is_some_and(|title| title.starts_with("# ")) {
        problems.push("the first line is no `# ` title".to_string());
    }
    if lines.next().is_none_or(|line| !line.trim().is_empty()) {
        problems.push("no blank line after the title".to_string());
    }
    for field in RUN_HEADER {
        let line = lines.next().unwrap_or("");
        let Some(value) = line.strip_prefix(&format!("- {field}: ")) else {
            problems.push(format!("`- {field}: …` is missing, found `{line}`"));
            continue;
        };
        let value = value.trim();
        let valid = match field {
            _ if value.is_empty() => false,
            "Commit" => {
                let hash = value.strip_suffix("-dirty").unwrap_or(value);
                (7..=40).contains(&hash.len()) && hash.chars().all(|c| c.is_ascii_hexdigit())
            }
            "Cores" => value.parse::<u32>().is_ok_and(|n| n > 0),
            _ => true,
        };
        if !valid {
            problems.push(format!("bad {field}: `{value}`"));
        }
    }
    problems
}

/// The subcommands that `shgen --help` lists under "Commands:", less `help`.
fn subcommands() -> Vec<String> {
    let output = shgen(&["--help"]);
    assert!(output.status.success());
    let help = String::from_utf8(output.stdout).unwrap();
    let commands: Vec<String> = help
        .lines()
        .skip_while(|line| line.trim() != "Commands:")
        .skip(1)
        .take_while(|line| !line.trim().is_empty())
        .filter_map(|line| line.split_whitespace().next())
        .filter(|name| *name != "help")
        .map(str::to_string)
        .collect();
    assert!(commands.len() >= 9, "the commands of shgen --help: {help}");
    commands
}

/// The commands that have no `## \`shgen <name>\`` heading in `text`.
fn commands_without_heading(text: &str, commands: &[String]) -> Result<Vec<String>, String> {
    let headings = headings(text)?;
    Ok(commands
        .iter()
        .filter(|name| {
            let start = format!("`shgen {name}`");
            !headings
                .iter()
                .any(|(level, text)| *level == 2 && text.starts_with(&start))
        })
        .cloned()
        .collect())
}

#[test]
fn every_code_block_is_closed() {
    let failures: Vec<String> = documents()
        .iter()
        .filter_map(|path| {
            prose(&read(path))
                .err()
                .map(|e| format!("{}: {e}", path.display()))
        })
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// What `check` finds wrong in each document, each line naming its file.
fn document_failures(check: impl Fn(&str, &Path) -> Result<Vec<String>, String>) -> Vec<String> {
    let mut failures = Vec::new();
    for path in documents() {
        match check(&read(&path), &path) {
            Ok(broken) => failures.extend(
                broken
                    .into_iter()
                    .map(|b| format!("{}: {b}", path.display())),
            ),
            Err(e) => failures.push(format!("{}: {e}", path.display())),
        }
    }
    failures
}

#[test]
fn every_relative_link_resolves() {
    let failures = document_failures(|text, path| broken_links(text, path.parent().unwrap()));
    assert!(
        failures.is_empty(),
        "links to no file:\n{}",
        failures.join("\n")
    );
}

#[test]
fn every_anchor_names_a_heading() {
    let failures = document_failures(broken_anchors);
    assert!(
        failures.is_empty(),
        "anchors that name no heading:\n{}",
        failures.join("\n")
    );
}

#[test]
fn the_readme_is_a_front_page() {
    let lines = read(&root().join("README.md")).lines().count();
    assert!(
        lines <= README_MAX_LINES,
        "README.md has {lines} lines, more than {README_MAX_LINES}: move the detail to docs/"
    );
}

#[test]
fn every_command_has_its_heading_in_the_cli_reference() {
    let commands = subcommands();
    let cli = read(&root().join("docs/cli.md"));
    let missing = commands_without_heading(&cli, &commands).unwrap();
    assert!(
        missing.is_empty(),
        "docs/cli.md has no \"## `shgen <name>`\" heading for {missing:?}"
    );
    // The README's table of commands links each one's heading.
    let readme = read(&root().join("README.md"));
    for name in &commands {
        let link = format!("(docs/cli.md#shgen-{name})");
        assert!(readme.contains(&link), "README.md does not link {link}");
    }
}

#[test]
fn every_run_file_names_its_commit_and_machine() {
    let files = markdown_in(RUNS);
    assert!(!files.is_empty(), "{RUNS} holds no Markdown file");
    let failures: Vec<String> = files
        .iter()
        .flat_map(|path| {
            run_header_problems(&read(path))
                .into_iter()
                .map(move |p| format!("{}: {p}", path.display()))
        })
        .collect();
    assert!(
        failures.is_empty(),
        "run files without their header (run {REFRESH_DOCS}):\n{}",
        failures.join("\n")
    );
}

#[test]
fn docs_runs_holds_exactly_what_refresh_docs_writes() {
    let mut written = refresh_docs_files(&read(&root().join(REFRESH_DOCS))).unwrap();
    written.sort();
    let mut present: Vec<String> = std::fs::read_dir(root().join(RUNS))
        .unwrap()
        .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    present.sort();
    assert_eq!(
        present, written,
        "{RUNS} (left) against the files {REFRESH_DOCS} writes (right)"
    );
}

/// The checks above, on documents made to fail them.
#[test]
fn the_checks_catch_what_they_look_for() {
    // Blocks: unclosed, closed by a shorter fence or by the other character.
    assert!(prose("```sh\nls\n").is_err());
    assert!(prose("````markdown\n```\n").is_err());
    assert!(prose("~~~\n```\n").is_err());
    assert!(prose("```\nx\n```rust\n").is_err());
    assert!(prose("````markdown\n```json\n{}\n```\n````\n").is_ok());
    assert!(prose("  ```\n  x\n  ```\n").is_ok());
    // A fence inside a block is its text.
    assert_eq!(
        prose("a\n````\n```\n# no heading\n````\nb\n").unwrap(),
        vec![(1, "a"), (6, "b")]
    );

    // Links: a missing file fails; code, anchors and the web do not count.
    let dir = root();
    let text = "[a](README.md) [b](docs/cli.md#shgen-emit) ![c](docs/forms.svg)\n\
                [d](#local) [e](https://example.com/x) `[f](nowhere.md)`\n\
                ``[g](`nowhere.md`)``\n\n```\n[h](nowhere.md)\n```\n";
    assert_eq!(broken_links(text, dir).unwrap(), Vec::<String>::new());
    assert_eq!(
        broken_links("x\n[a](no/such/file.md#top)\n\n[b](README.md)", dir).unwrap(),
        vec!["line 2: no/such/file.md#top"]
    );
    assert_eq!(
        broken_links("a `code\nspan` [b](nowhere.md)", dir).unwrap(),
        vec!["line 2: nowhere.md"]
    );
    assert_eq!(
        broken_links(
            "a `x\n\n[b](nowhere.md)` c\n```\nd\n```\n[e](nowhere.md)",
            dir
        )
        .unwrap(),
        vec!["line 3: nowhere.md", "line 7: nowhere.md"]
    );
    assert_eq!(without_code_spans("a `x` b ``y`z`` c ` d"), "a  b  c ` d");

    // Anchors: GitHub's, numbered when repeated.
    let text = "# A title\n## `shgen emit`\n## The default run's results\n## Twice\n## Twice\n";
    let found = anchors(text).unwrap();
    for anchor in [
        "a-title",
        "shgen-emit",
        "the-default-runs-results",
        "twice",
        "twice-1",
    ] {
        assert!(found.contains(anchor), "{anchor} in {found:?}");
    }
    let readme = root().join("README.md");
    assert_eq!(
        broken_anchors(
            "[a](#in-engines) [b](#nowhere) [c](docs/cli.md#shgen-nothing)",
            &readme
        )
        .unwrap(),
        vec!["line 1: #nowhere", "line 1: docs/cli.md#shgen-nothing"]
    );

    // Headings: only `##` outside code blocks, starting with the command.
    let commands = ["emit".to_string(), "ops".to_string()];
    let text = "## `shgen emit`\n```\n## `shgen ops`\n```\n### `shgen ops`\n## `shgen opsx`\n";
    assert_eq!(
        commands_without_heading(text, &commands).unwrap(),
        vec!["ops"]
    );

    // The runs' list: the names up to the closing parenthesis.
    let script = "x=1\nruns=(\n  a.md\n  # a note\n\n  b.svg\n)\nruns+=(c.md)\n";
    assert_eq!(refresh_docs_files(script).unwrap(), ["a.md", "b.svg"]);
    assert!(refresh_docs_files("runs=(a.md)\n").is_err());
    assert!(refresh_docs_files("runs=(\n  a.md\n").is_err());
    assert!(refresh_docs_files("runs=(\n  a.md b.md\n)\n").is_err());

    // The runs' header: every field, in order, filled.
    let good = "# A run\n\n- Commit: 0123abc-dirty\n- Date: 2025-01-01 00:00 UTC\n- CPU: AMD EPYC\n\
                - Cores: 2\n- Adapter: none: the CPU only\n- Command: `shgen isa`\n\nBody\n";
    assert_eq!(run_header_problems(good), Vec::<String>::new());
    for (bad, problem) in [
        ("0123abc", "A run"),
        ("- Commit: 0123abc-dirty\n", "- Commit: g123abc\n"),
        ("- Commit: 0123abc-dirty\n", "- Commit: 0123\n"),
        ("- Cores: 2\n", "- Cores: two\n"),
        ("- Adapter: none: the CPU only\n", "- Adapter: \n"),
        ("- Adapter: none: the CPU only\n", ""),
        (
            "- CPU: AMD EPYC\n- Cores: 2\n",
            "- Cores: 2\n- CPU: AMD EPYC\n",
        ),
        ("# A run\n\n", "# A run\n"),
    ] {
        let text = good.replacen(bad, problem, 1);
        assert!(!run_header_problems(&text).is_empty(), "{text}");
    }
}
