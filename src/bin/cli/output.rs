//! The output convention shared by every subcommand (documented in `bipedyn --help` and the README):
//!
//! * the result goes to standard output, or with `-o FILE` (repeatable) to files instead;
//! * `--format table|json|csv` chooses its form: `table` for people (units in every header), `json` the full
//!   machine-readable summary, `csv` the command's data rows (units in the header). Without `--format`, standard
//!   output gets `table` and each `-o FILE` the format its extension names (`.json`, `.csv`; any other: `table`);
//! * files are written all together or not at all (temporary files renamed into place when the command has
//!   succeeded), never over an input and never two outputs into one file;
//! * notes, warnings and progress bars go to standard error, progress bars only on a terminal; `--quiet` silences
//!   them (errors are still reported).

use std::io::{IsTerminal as _, Write as _};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;

use super::CliResult;

/// Held while output files are being written and renamed: the Ctrl-C handler takes it before exiting, so an
/// interrupt never leaves a temporary or partial file.
pub static COMMIT: Mutex<()> = Mutex::new(());

static QUIET: AtomicBool = AtomicBool::new(false);

/// Form of the result.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// For people: aligned tables with units in the headers.
    #[value(alias = "text")]
    Table,
    /// The full summary as one JSON document.
    Json,
    /// The command's data rows as CSV, units in the header.
    Csv,
}

/// Output options, the same on every subcommand.
#[derive(clap::Args, Debug, Clone)]
#[command(next_help_heading = "Output")]
pub struct OutputArgs {
    /// Form of the result: table (for people), json (full summary) or csv (the data rows). Default: table on
    /// standard output; for each -o FILE the format its extension names (.json, .csv; any other: table).
    #[arg(long, value_enum)]
    pub format: Option<Format>,
    /// Write the result to FILE instead of standard output. Repeat for several files (e.g. -o run.csv -o
    /// run.json); `-o -` is standard output (in --format, default table). All files are written or none, never
    /// over an input.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    pub output: Vec<PathBuf>,
    /// No notes, warnings or progress bars on standard error (errors are still reported).
    #[arg(short, long)]
    pub quiet: bool,
}

/// A table: a header (each with its unit) and rows of formatted cells.
#[derive(Debug, Default, Clone)]
pub struct Table {
    /// Column headers, e.g. `t [s]`.
    pub header: Vec<String>,
    /// Rows, each as long as the header.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// A table with these headers.
    pub fn new<S: Into<String>>(header: impl IntoIterator<Item = S>) -> Self {
        Self {
            header: header.into_iter().map(Into::into).collect(),
            rows: Vec::new(),
        }
    }
    /// Appends a row.
    pub fn row<S: Into<String>>(&mut self, cells: impl IntoIterator<Item = S>) {
        self.rows.push(cells.into_iter().map(Into::into).collect());
    }
    /// Aligned text: text columns left, numbers right, indented by two spaces.
    pub fn text(&self) -> String {
        let n = self.header.len();
        let mut width = vec![0; n];
        for r in std::iter::once(&self.header).chain(&self.rows) {
            for (k, c) in r.iter().enumerate().take(n) {
                width[k] = width[k].max(c.chars().count());
            }
        }
        let numeric: Vec<bool> = (0..n)
            .map(|k| {
                !self.rows.is_empty()
                    && self
                        .rows
                        .iter()
                        .all(|r| r.get(k).is_some_and(|c| c.parse::<f64>().is_ok()))
            })
            .collect();
        let mut s = String::new();
        for r in std::iter::once(&self.header).chain(&self.rows) {
            let mut line = String::from(" ");
            for (k, c) in r.iter().enumerate().take(n) {
                let pad = width[k] - c.chars().count();
                line.push(' ');
                if numeric[k] {
                    line.extend(std::iter::repeat_n(' ', pad));
                    line.push_str(c);
                } else {
                    line.push_str(c);
                    line.extend(std::iter::repeat_n(' ', pad));
                }
            }
            s.push_str(line.trim_end());
            s.push('\n');
        }
        s
    }
    /// CSV text (fields quoted where needed).
    pub fn csv(&self) -> Result<Vec<u8>, Box<dyn std::error::Error>> {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(&self.header)?;
        for r in &self.rows {
            w.write_record(r)?;
        }
        Ok(w.into_inner().map_err(|e| e.to_string())?)
    }
}

/// A result in its three forms.
pub struct Report {
    /// The text for people (`table`).
    pub table: String,
    /// The full summary (`json`).
    pub json: serde_json::Value,
    /// The data rows (`csv`).
    pub csv: Table,
}

/// Standard output failed (a closed pipe ends the program quietly; other errors are reported).
#[derive(Debug)]
pub struct StdoutError(pub std::io::Error);

impl std::fmt::Display for StdoutError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "standard output: {}", self.0)
    }
}

impl std::error::Error for StdoutError {}

/// Whether `--quiet` is in force.
pub fn quiet() -> bool {
    QUIET.load(Ordering::Relaxed)
}

/// A note on standard error (`bipedyn: …`), unless `--quiet`. A failing standard error is ignored.
pub fn note(msg: impl std::fmt::Display) {
    if !quiet() {
        let _ = writeln!(std::io::stderr(), "bipedyn: {msg}");
    }
}

/// A progress bar of `len` items on standard error, drawn only when standard error is a terminal and not
/// `--quiet`.
pub fn progress(len: usize, what: &str) -> indicatif::ProgressBar {
    if quiet() || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(len as u64);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "{msg} [{bar:30}] {pos}/{len} ({elapsed}, {eta} left)",
    ) {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message(what.to_string());
    bar
}

/// The `(done, total)` progress callback of the sim crate's long calls, drawn on `bar`.
pub fn tick(bar: &indicatif::ProgressBar) -> impl FnMut(usize, usize) + '_ {
    move |i, n| {
        bar.set_length(n as u64);
        bar.set_position(i as u64);
    }
}

fn is_stdout(p: &Path) -> bool {
    p.as_os_str() == "-"
}

fn format_of(explicit: Option<Format>, path: Option<&Path>) -> Format {
    if let Some(f) = explicit {
        return f;
    }
    match path.and_then(|p| p.extension()).and_then(|e| e.to_str()) {
        Some(e) if e.eq_ignore_ascii_case("json") => Format::Json,
        Some(e) if e.eq_ignore_ascii_case("csv") => Format::Csv,
        _ => Format::Table,
    }
}

fn render(r: &Report, f: Format) -> Result<Vec<u8>, Box<dyn std::error::Error>> {
    Ok(match f {
        Format::Table => r.table.clone().into_bytes(),
        Format::Json => {
            let mut s = serde_json::to_string_pretty(&r.json)?;
            s.push('\n');
            s.into_bytes()
        }
        Format::Csv => r.csv.csv()?,
    })
}

/// Writes `bytes` to standard output.
pub fn stdout(bytes: &[u8]) -> CliResult {
    let mut out = std::io::stdout().lock();
    out.write_all(bytes)
        .and_then(|_| out.flush())
        .map_err(|e| Box::new(StdoutError(e)) as _)
}

impl OutputArgs {
    /// Sets `--quiet` and checks the outputs against the inputs and each other before any work is done.
    pub fn check(&self, inputs: &[&Path]) -> CliResult {
        QUIET.store(self.quiet, Ordering::Relaxed);
        if self.output.iter().filter(|p| is_stdout(p)).count() > 1 {
            return Err("-o - (standard output) given twice".into());
        }
        let outs: Vec<&Path> = self.files().collect();
        bipedyn::io::check_outputs(inputs, &outs)?;
        Ok(())
    }

    /// The output files (`-o` other than `-`).
    fn files(&self) -> impl Iterator<Item = &Path> {
        self.output
            .iter()
            .filter(|p| !is_stdout(p))
            .map(PathBuf::as_path)
    }

    /// Emits the result: to every `-o` file (all or none), then to standard output if no `-o` is given or `-o -`
    /// is.
    pub fn emit(&self, r: &Report) -> CliResult {
        let mut files = Vec::with_capacity(self.output.len());
        for p in self.files() {
            files.push((p, render(r, format_of(self.format, Some(p)))?));
        }
        if !files.is_empty() {
            self.write_files(&files)?;
        }
        if self.output.is_empty() || self.output.iter().any(|p| is_stdout(p)) {
            stdout(&render(r, format_of(self.format, None))?)?;
        }
        Ok(())
    }

    /// Writes these files all together or none (holding [`COMMIT`]), with a note per file.
    pub fn write_files(&self, files: &[(&Path, Vec<u8>)]) -> CliResult {
        let pairs: Vec<(&Path, &[u8])> = files.iter().map(|(p, b)| (*p, b.as_slice())).collect();
        {
            let _guard = COMMIT.lock().unwrap_or_else(|e| e.into_inner());
            bipedyn::io::write_all_or_nothing(&pairs)?;
        }
        for (p, b) in files {
            note(format_args!("wrote {} ({} bytes)", p.display(), b.len()));
        }
        Ok(())
    }
}

/// A number with `digits` significant decimals, as used in tables.
pub fn num(x: f64, decimals: usize) -> String {
    format!("{x:.decimals$}")
}
