//! File input and output shared by the `bipedyn` program and by users of the library: the joint-trajectory CSV
//! reader (with typed errors naming the row and column at fault), and output files written all together or not at
//! all, never over an input.
//!
//! # Trajectory CSV
//!
//! [`read_trajectory`] reads one of two layouts (`#` starts a comment line, blank lines are skipped, fields are
//! trimmed):
//!
//! * **plain**: `time, θ1, …, θ11` per row (seconds, then the joint angles of biped11 in the paper's order), with
//!   or without a header row (a first row whose first field is not a number is a header);
//! * **named**: a header naming its columns, as the gait CSV of `bipedyn gait` does: a time column `t` or
//!   `time`, one column `q_<joint>` per joint of [`JOINT_NAMES`] and, optionally, a `support` column (`double`,
//!   `left`, `right`). Other columns are ignored. A header may carry its unit in brackets (`t [s]`,
//!   `q_left_knee [rad]`); an angle unit there must agree with the unit asked for.
//!
//! Angles come back in radians.

use std::fs;
use std::io::Read;
use std::path::{Path, PathBuf};

use bipedyn_core::gait::plan::Support;
use bipedyn_core::model::biped11::JOINT_NAMES;

/// Number of joint angles per row (biped11).
pub const JOINTS: usize = JOINT_NAMES.len();

/// Unit of the joint angles in a trajectory file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AngleUnit {
    /// Degrees.
    Degree,
    /// Radians.
    Radian,
}

impl AngleUnit {
    /// The unit's symbol as written in headers: `deg` or `rad`.
    pub const fn as_str(self) -> &'static str {
        match self {
            AngleUnit::Degree => "deg",
            AngleUnit::Radian => "rad",
        }
    }
    /// The angle `x` given in this unit, in radians.
    pub fn to_radians(self, x: f64) -> f64 {
        match self {
            AngleUnit::Degree => x.to_radians(),
            AngleUnit::Radian => x,
        }
    }
    /// The angle `x` (radians) in this unit.
    pub fn from_radians(self, x: f64) -> f64 {
        match self {
            AngleUnit::Degree => x.to_degrees(),
            AngleUnit::Radian => x,
        }
    }
}

/// A joint trajectory of biped11 read from CSV.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    /// Sample times (s), one per row, in file order.
    pub time: Vec<f64>,
    /// Joint angles (rad), row-major: `q[k * JOINTS + j]` is joint `j` at sample `k`.
    pub q: Vec<f64>,
    /// The support of each sample, when the file has a `support` column.
    pub support: Option<Vec<Support>>,
}

impl Trajectory {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time.len()
    }
    /// True when there is no sample.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }
}

/// What is wrong with a trajectory file. Rows are the file's line numbers (1-based); columns are 1-based.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CsvError {
    /// The file could not be read.
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// The text is not CSV (e.g. not UTF-8, or an unterminated quote).
    #[error("row {row}: {message}")]
    Malformed {
        /// Line of the fault.
        row: u64,
        /// What the CSV parser says.
        message: String,
    },
    /// A row has the wrong number of fields.
    #[error("row {row}: expected {expected} columns ({what}), found {found}")]
    Columns {
        /// Line of the row.
        row: u64,
        /// Fields needed.
        expected: usize,
        /// Fields found.
        found: usize,
        /// What the columns are.
        what: &'static str,
    },
    /// A named header lacks a column the trajectory needs.
    #[error("header: no column '{name}' (a named header needs t or time, and q_<joint> for every joint)")]
    MissingColumn {
        /// The column missing.
        name: String,
    },
    /// A named header has the same column twice.
    #[error("header: column '{name}' appears twice (columns {first} and {second})")]
    DuplicateColumn {
        /// The column name.
        name: String,
        /// Its first position.
        first: usize,
        /// Its second position.
        second: usize,
    },
    /// A header states an angle unit other than the one asked for.
    #[error(
        "header: column '{column}' is in {found}, but the angles were said to be in {expected}"
    )]
    UnitMismatch {
        /// The column header.
        column: String,
        /// The unit in the header.
        found: String,
        /// The unit asked for.
        expected: &'static str,
    },
    /// A field that should be a number is not one.
    #[error("row {row} column {column} ({name}): '{field}' is not a number")]
    NotANumber {
        /// Line of the row.
        row: u64,
        /// Column (1-based).
        column: usize,
        /// Column name.
        name: String,
        /// The field as written.
        field: String,
    },
    /// A number is infinite or NaN.
    #[error("row {row} column {column} ({name}): {value} is not finite")]
    NotFinite {
        /// Line of the row.
        row: u64,
        /// Column (1-based).
        column: usize,
        /// Column name.
        name: String,
        /// The value.
        value: f64,
    },
    /// A `support` field is not `double`, `left` or `right`.
    #[error("row {row} column {column} (support): '{field}' is not double, left or right")]
    BadSupport {
        /// Line of the row.
        row: u64,
        /// Column (1-based).
        column: usize,
        /// The field as written.
        field: String,
    },
    /// No sample at all.
    #[error("no data rows")]
    Empty,
}

/// Column layout of a trajectory file.
enum Layout {
    /// `time, θ1…θ11`.
    Plain,
    /// Column index of time, of each joint, and of the support.
    Named {
        time: usize,
        joints: [usize; JOINTS],
        support: Option<usize>,
        width: usize,
    },
}

/// Splits `name [unit]` into the name and the unit.
fn split_unit(h: &str) -> (&str, Option<&str>) {
    match (h.find('['), h.ends_with(']')) {
        (Some(i), true) => (h[..i].trim_end(), Some(h[i + 1..h.len() - 1].trim())),
        _ => (h, None),
    }
}

fn named_layout(header: &csv::StringRecord, unit: AngleUnit) -> Result<Layout, CsvError> {
    let mut seen: Vec<(&str, usize)> = Vec::new();
    let (mut time, mut support) = (None, None);
    let mut joints = [usize::MAX; JOINTS];
    for (k, h) in header.iter().enumerate() {
        let (name, u) = split_unit(h);
        if let Some(&(_, first)) = seen.iter().find(|(n, _)| *n == name) {
            return Err(CsvError::DuplicateColumn {
                name: name.to_string(),
                first: first + 1,
                second: k + 1,
            });
        }
        seen.push((name, k));
        if name == "t" || name == "time" {
            time = Some(k);
        } else if name == "support" {
            support = Some(k);
        } else if let Some(j) = name
            .strip_prefix("q_")
            .and_then(|j| JOINT_NAMES.iter().position(|n| *n == j))
        {
            if let Some(u) = u {
                if u != unit.as_str() {
                    return Err(CsvError::UnitMismatch {
                        column: h.to_string(),
                        found: u.to_string(),
                        expected: unit.as_str(),
                    });
                }
            }
            joints[j] = k;
        }
    }
    let time = time.ok_or_else(|| CsvError::MissingColumn { name: "t".into() })?;
    if let Some(j) = joints.iter().position(|&k| k == usize::MAX) {
        return Err(CsvError::MissingColumn {
            name: format!("q_{}", JOINT_NAMES[j]),
        });
    }
    Ok(Layout::Named {
        time,
        joints,
        support,
        width: header.len(),
    })
}

fn number(
    field: &str,
    row: u64,
    column: usize,
    name: impl FnOnce() -> String,
) -> Result<f64, CsvError> {
    match field.parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(value) => Err(CsvError::NotFinite {
            row,
            column: column + 1,
            name: name(),
            value,
        }),
        Err(_) => Err(CsvError::NotANumber {
            row,
            column: column + 1,
            name: name(),
            field: field.to_string(),
        }),
    }
}

fn plain_name(k: usize) -> String {
    if k == 0 {
        "time".into()
    } else {
        JOINT_NAMES[k - 1].to_string()
    }
}

/// Reads a joint trajectory of biped11 from CSV text (layouts in the [module documentation](self)).
///
/// Every number must be finite. The times are returned as written; whether they increase, and whether there are
/// enough samples for an algorithm, is checked by the algorithm (e.g. `JointTrajectory::from_positions`).
pub fn read_trajectory<R: Read>(reader: R, unit: AngleUnit) -> Result<Trajectory, CsvError> {
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(false)
        .comment(Some(b'#'))
        .trim(csv::Trim::All)
        .flexible(true)
        .from_reader(reader);
    let mut layout: Option<Layout> = None;
    let mut out = Trajectory {
        time: Vec::new(),
        q: Vec::new(),
        support: None,
    };
    let mut rec = csv::StringRecord::new();
    loop {
        match rdr.read_record(&mut rec) {
            Ok(true) => {}
            Ok(false) => break,
            Err(e) => {
                let row = e.position().map_or(0, |p| p.line());
                let message = e.to_string();
                return Err(match e.into_kind() {
                    csv::ErrorKind::Io(e) => CsvError::Io(e),
                    _ => CsvError::Malformed { row, message },
                });
            }
        }
        let row = rec.position().map_or(0, |p| p.line());
        if rec.iter().all(str::is_empty) {
            continue;
        }
        let lay = match &layout {
            Some(l) => l,
            None => {
                let first = rec.get(0).unwrap_or("");
                if first.parse::<f64>().is_ok() {
                    layout.insert(Layout::Plain)
                } else {
                    let l = if rec.len() == JOINTS + 1
                        && !rec.iter().any(|h| split_unit(h).0.starts_with("q_"))
                    {
                        Layout::Plain
                    } else {
                        named_layout(&rec, unit)?
                    };
                    if let Layout::Named {
                        support: Some(_), ..
                    } = l
                    {
                        out.support = Some(Vec::new());
                    }
                    layout = Some(l);
                    continue; // the header
                }
            }
        };
        match lay {
            Layout::Plain => {
                if rec.len() != JOINTS + 1 {
                    return Err(CsvError::Columns {
                        row,
                        expected: JOINTS + 1,
                        found: rec.len(),
                        what: "time and 11 joint angles",
                    });
                }
                for (k, f) in rec.iter().enumerate() {
                    let x = number(f, row, k, || plain_name(k))?;
                    if k == 0 {
                        out.time.push(x);
                    } else {
                        out.q.push(unit.to_radians(x));
                    }
                }
            }
            Layout::Named {
                time,
                joints,
                support,
                width,
            } => {
                if rec.len() != *width {
                    return Err(CsvError::Columns {
                        row,
                        expected: *width,
                        found: rec.len(),
                        what: "as many as the header",
                    });
                }
                let t = *time;
                out.time.push(number(&rec[t], row, t, || "t".into())?);
                for (j, &k) in joints.iter().enumerate() {
                    let x = number(&rec[k], row, k, || format!("q_{}", JOINT_NAMES[j]))?;
                    out.q.push(unit.to_radians(x));
                }
                if let (Some(k), Some(s)) = (support, out.support.as_mut()) {
                    let f = &rec[*k];
                    s.push(bipedyn_core::names::Named::from_name(f).map_err(|_| {
                        CsvError::BadSupport {
                            row,
                            column: k + 1,
                            field: f.to_string(),
                        }
                    })?);
                }
            }
        }
    }
    if out.time.is_empty() {
        return Err(CsvError::Empty);
    }
    Ok(out)
}

/// What went wrong choosing or writing output files. Each names the path at fault.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OutputError {
    /// An output is also an input (the same file, possibly through a link).
    #[error("{output}: this output is also the input {input}; refusing to overwrite it")]
    OutputIsInput {
        /// The output path as given.
        output: PathBuf,
        /// The input path as given.
        input: PathBuf,
    },
    /// Two outputs are the same file.
    #[error("{second}: the same file as the output {first}; each output needs its own file")]
    SameOutput {
        /// The first output.
        first: PathBuf,
        /// The second output.
        second: PathBuf,
    },
    /// The folder of an output does not exist, or an output is a folder.
    #[error("{path}: {why}")]
    BadPath {
        /// The output path.
        path: PathBuf,
        /// What is wrong.
        why: &'static str,
    },
    /// Writing or renaming failed.
    #[error("{path}: {source}")]
    Io {
        /// The output path.
        path: PathBuf,
        /// The error.
        source: std::io::Error,
    },
}

/// A file's identity: its device and inode where the file exists (so hard links and symbolic links compare
/// equal), else the canonical path of its folder joined with its name.
#[derive(PartialEq, Eq, Debug)]
enum FileId {
    #[cfg(unix)]
    Inode(u64, u64),
    Path(PathBuf),
}

fn file_id(p: &Path) -> Option<FileId> {
    if let Ok(m) = fs::metadata(p) {
        #[cfg(unix)]
        {
            use std::os::unix::fs::MetadataExt;
            return Some(FileId::Inode(m.dev(), m.ino()));
        }
        #[cfg(not(unix))]
        {
            let _ = m;
            return fs::canonicalize(p).ok().map(FileId::Path);
        }
    }
    let name = p.file_name()?;
    let parent = match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    Some(FileId::Path(fs::canonicalize(parent).ok()?.join(name)))
}

/// Checks that no output is an input and that no two outputs are the same file (compared by device and inode
/// where the file exists, else by canonical path), that the folder of each output exists and that no output is a
/// folder.
pub fn check_outputs(inputs: &[&Path], outputs: &[&Path]) -> Result<(), OutputError> {
    let ins: Vec<_> = inputs.iter().map(|p| (p, file_id(p))).collect();
    let mut outs: Vec<(&Path, FileId)> = Vec::new();
    for &o in outputs {
        if o.is_dir() {
            return Err(OutputError::BadPath {
                path: o.to_path_buf(),
                why: "is a folder, not a file",
            });
        }
        let Some(id) = file_id(o) else {
            return Err(OutputError::BadPath {
                path: o.to_path_buf(),
                why: "its folder does not exist",
            });
        };
        if let Some((i, _)) = ins.iter().find(|(_, i)| i.as_ref() == Some(&id)) {
            return Err(OutputError::OutputIsInput {
                output: o.to_path_buf(),
                input: i.to_path_buf(),
            });
        }
        if let Some((first, _)) = outs.iter().find(|(_, i)| *i == id) {
            return Err(OutputError::SameOutput {
                first: first.to_path_buf(),
                second: o.to_path_buf(),
            });
        }
        outs.push((o, id));
    }
    Ok(())
}

fn temp_path(p: &Path, k: usize) -> PathBuf {
    let name = p
        .file_name()
        .map(|n| n.to_string_lossy())
        .unwrap_or_default();
    let tmp = format!(".{name}.bipedyn-tmp-{}-{k}", std::process::id());
    match p.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.join(tmp),
        _ => PathBuf::from(tmp),
    }
}

/// Writes every `(path, contents)` pair, or none: each goes to a temporary file in its target's folder, and
/// only when all are written (and flushed to the disk) are they renamed into place. On an error the temporary
/// files are removed and no target is touched, so a failed write never leaves a partial or truncated file.
/// (Should a rename fail after others succeeded, those already renamed are removed too.)
pub fn write_all_or_nothing(files: &[(&Path, &[u8])]) -> Result<(), OutputError> {
    use std::io::Write as _;
    let mut temps: Vec<PathBuf> = Vec::with_capacity(files.len());
    let cleanup = |temps: &[PathBuf]| {
        for t in temps {
            let _ = fs::remove_file(t);
        }
    };
    for (k, (path, bytes)) in files.iter().enumerate() {
        let tmp = temp_path(path, k);
        let res = fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)
            .and_then(|mut f| {
                temps.push(tmp.clone());
                f.write_all(bytes)?;
                f.sync_all()
            });
        if let Err(source) = res {
            cleanup(&temps);
            return Err(OutputError::Io {
                path: path.to_path_buf(),
                source,
            });
        }
    }
    for (k, ((path, _), tmp)) in files.iter().zip(&temps).enumerate() {
        if let Err(source) = fs::rename(tmp, path) {
            cleanup(&temps[k..]);
            for (p, _) in &files[..k] {
                let _ = fs::remove_file(p);
            }
            return Err(OutputError::Io {
                path: path.to_path_buf(),
                source,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plain_row(t: f64) -> String {
        let mut s = format!("{t}");
        for k in 0..JOINTS {
            s.push_str(&format!(",{}", k as f64));
        }
        s
    }

    #[test]
    fn reads_plain_rows_with_and_without_header() {
        let text = format!(
            "# c\ntime,a,b,c,d,e,f,g,h,i,j,k\n{}\n\n{}\n",
            plain_row(0.0),
            plain_row(0.1)
        );
        let t = read_trajectory(text.as_bytes(), AngleUnit::Degree).unwrap();
        assert_eq!(t.time, vec![0.0, 0.1]);
        assert_eq!(t.q.len(), 2 * JOINTS);
        assert!((t.q[JOINTS + 3] - 3f64.to_radians()).abs() < 1e-15);
        assert!(t.support.is_none());
        let t2 = read_trajectory(plain_row(0.0).as_bytes(), AngleUnit::Radian).unwrap();
        assert_eq!(t2.q[3], 3.0);
    }

    #[test]
    fn reads_named_columns_with_support_in_any_order() {
        let mut header = vec!["support".to_string(), "x [m]".into()];
        header.extend(JOINT_NAMES.iter().rev().map(|j| format!("q_{j} [rad]")));
        header.push("t [s]".into());
        let mut row = vec!["left".to_string(), "9".into()];
        row.extend((0..JOINTS).rev().map(|k| format!("{}", k as f64 / 10.0)));
        row.push("0.5".into());
        let text = format!("{}\n{}\n", header.join(","), row.join(","));
        let t = read_trajectory(text.as_bytes(), AngleUnit::Radian).unwrap();
        assert_eq!(t.time, vec![0.5]);
        assert_eq!(t.q[2], 0.2);
        assert_eq!(t.support, Some(vec![Support::Left]));
        // The header says rad; the user said deg.
        let e = read_trajectory(text.as_bytes(), AngleUnit::Degree).unwrap_err();
        assert!(matches!(e, CsvError::UnitMismatch { .. }), "{e}");
        let bad = text.replace("\nleft,", "\nup,");
        let e = read_trajectory(bad.as_bytes(), AngleUnit::Radian).unwrap_err();
        assert!(e.to_string().contains("'up'"), "{e}");
    }

    #[test]
    fn errors_name_the_row_column_and_value() {
        let text = format!(
            "{}\n{}\n",
            plain_row(0.0),
            plain_row(0.1).replace(",4,", ",x,")
        );
        let e = read_trajectory(text.as_bytes(), AngleUnit::Radian).unwrap_err();
        assert_eq!(
            e.to_string(),
            "row 2 column 6 (left_ankle_pitch): 'x' is not a number"
        );
        let text = format!("{}\n", plain_row(0.0).replace(",4,", ",inf,"));
        let e = read_trajectory(text.as_bytes(), AngleUnit::Radian).unwrap_err();
        assert!(e.to_string().contains("inf is not finite"), "{e}");
        let e = read_trajectory("0,1,2\n".as_bytes(), AngleUnit::Radian).unwrap_err();
        assert!(e.to_string().contains("expected 12 columns"), "{e}");
        let e = read_trajectory("t,q_waist\n".as_bytes(), AngleUnit::Radian).unwrap_err();
        assert!(e.to_string().contains("q_left_hip_roll"), "{e}");
        let e = read_trajectory("# only a comment\n".as_bytes(), AngleUnit::Radian).unwrap_err();
        assert!(matches!(e, CsvError::Empty));
        let e = read_trajectory(&b"t,\xff\n"[..], AngleUnit::Radian).unwrap_err();
        assert!(matches!(e, CsvError::Malformed { .. }), "{e}");
    }

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("bipedyn-io-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&d);
        fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn outputs_are_all_written_or_none() {
        let d = scratch("atomic");
        let (a, b) = (d.join("a.csv"), d.join("missing").join("b.json"));
        let e = write_all_or_nothing(&[(&a, b"1"), (&b, b"2")]).unwrap_err();
        assert!(e.to_string().contains("b.json"), "{e}");
        assert_eq!(fs::read_dir(&d).unwrap().count(), 0, "nothing left behind");
        let c = d.join("c.json");
        write_all_or_nothing(&[(&a, b"1"), (&c, b"2")]).unwrap();
        assert_eq!(fs::read(&a).unwrap(), b"1");
        assert_eq!(fs::read(&c).unwrap(), b"2");
        assert_eq!(fs::read_dir(&d).unwrap().count(), 2);
        fs::remove_dir_all(&d).ok();
    }

    #[test]
    fn an_output_may_not_be_an_input_or_another_output() {
        let d = scratch("same");
        let a = d.join("a.json");
        fs::write(&a, "{}").unwrap();
        let via_dot = d.join(".").join("a.json");
        let e = check_outputs(&[&a], &[&via_dot]).unwrap_err();
        assert!(matches!(e, OutputError::OutputIsInput { .. }), "{e}");
        #[cfg(unix)]
        {
            let hard = d.join("hard.json");
            fs::hard_link(&a, &hard).unwrap();
            let soft = d.join("soft.json");
            std::os::unix::fs::symlink(&a, &soft).unwrap();
            assert!(check_outputs(&[&a], &[&hard]).is_err());
            assert!(check_outputs(&[&a], &[&soft]).is_err());
        }
        let n = d.join("new.csv");
        let e = check_outputs(&[], &[&n, &d.join(".").join("new.csv")]).unwrap_err();
        assert!(matches!(e, OutputError::SameOutput { .. }), "{e}");
        assert!(check_outputs(&[&a], &[&n, &d.join("other.csv")]).is_ok());
        let e = check_outputs(&[], &[&d.join("nope").join("x.csv")]).unwrap_err();
        assert!(e.to_string().contains("folder does not exist"), "{e}");
        let e = check_outputs(&[], &[&d]).unwrap_err();
        assert!(e.to_string().contains("is a folder"), "{e}");
        fs::remove_dir_all(&d).ok();
    }
}
