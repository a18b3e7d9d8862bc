//! `docs/ffi.md` must agree with the library: its status-code table and its state-layout
//! table are checked against what the library reports (doc comments and tables drift;
//! MGIS documents `update` as `s1 = s0`).

use std::ffi::{CStr, c_char};
use std::path::PathBuf;

fn doc() -> String {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../docs/ffi.md");
    std::fs::read_to_string(p).expect("docs/ffi.md")
}

/// Rows of the table between `<!-- tag -->` and `<!-- /tag -->`, header rows dropped.
fn rows(doc: &str, tag: &str) -> Vec<Vec<String>> {
    let start = doc.find(&format!("<!-- {tag} -->")).expect("table start");
    let end = doc.find(&format!("<!-- /{tag} -->")).expect("table end");
    doc[start..end]
        .lines()
        .filter(|l| l.starts_with('|'))
        .skip(2)
        .map(|l| {
            l.trim_matches('|')
                .split('|')
                .map(|c| c.trim().trim_matches('`').to_string())
                .collect()
        })
        .collect()
}

fn c_str(p: *const c_char) -> String {
    // SAFETY: the library returns static NUL-terminated strings.
    unsafe { CStr::from_ptr(p) }.to_str().unwrap().to_string()
}

#[test]
fn status_table_matches_the_library() {
    let table = rows(&doc(), "status-table");
    let known: Vec<i32> = (-10..1000)
        .filter(|&c| c_str(lrb::lrb_status_name(c)) != "LRB_UNKNOWN_STATUS")
        .collect();
    assert_eq!(
        table.len(),
        known.len(),
        "every status code is documented once"
    );
    for row in &table {
        let code: i32 = row[1].parse().unwrap();
        assert_eq!(c_str(lrb::lrb_status_name(code)), row[0], "{row:?}");
        assert_eq!(
            row[3] == "**yes**",
            lrb::lrb_status_is_recoverable(code),
            "recoverable column of {}",
            row[0]
        );
    }
}

/// The table's offset column: `24 + k` for the history block.
fn offset_of(cell: &str, fixed: usize) -> usize {
    match cell.strip_prefix(&format!("{fixed} + ")) {
        Some("k") => fixed,
        _ => cell.parse().unwrap(),
    }
}

#[test]
fn state_table_matches_the_library() {
    let table = rows(&doc(), "state-table");
    let fixed = lrb::LRB_STATE_FIXED_LEN;
    assert!(doc().contains(&format!("`LRB_STATE_FIXED_LEN` = {fixed}")));
    // Every fixed entry, then one row for the history block `eps_max[k]`.
    assert_eq!(table.len(), fixed + 1);
    let mut p = std::ptr::null_mut();
    // SAFETY: NUL-terminated name, valid out-pointer.
    let rc = unsafe { lrb::lrb_params_preset(c"thesis-lrb".as_ptr(), &mut p) };
    assert_eq!(rc, lrb::LRB_OK);
    for (i, row) in table.iter().enumerate() {
        let (mut name, mut unit, mut descr, mut offset) =
            (std::ptr::null(), std::ptr::null(), std::ptr::null(), 0usize);
        // SAFETY: live params, valid out-pointers.
        let rc =
            unsafe { lrb::lrb_state_variable(p, i, &mut name, &mut unit, &mut descr, &mut offset) };
        assert_eq!(rc, lrb::LRB_OK);
        assert_eq!(offset_of(&row[0], fixed), offset, "offset of entry {i}");
        let name = c_str(name);
        let want = if i < fixed {
            name.clone()
        } else {
            "eps_max[k]".into()
        };
        assert_eq!(row[1], want, "name of entry {i}");
        assert_eq!(row[2], c_str(unit), "unit of entry {i}");
    }
    // SAFETY: freed once.
    unsafe { lrb::lrb_params_free(p) };
}

/// The backticked names of the first column of the response table.
fn documented_response_names(doc: &str) -> Vec<String> {
    let start = doc.find("<!-- response-table -->").expect("table start");
    let end = doc.find("<!-- /response-table -->").expect("table end");
    doc[start..end]
        .lines()
        .filter(|l| l.starts_with('|'))
        .skip(2)
        .flat_map(|l| {
            let first = l
                .trim_matches('|')
                .split('|')
                .next()
                .unwrap_or("")
                .to_string();
            first
                .split('`')
                .skip(1)
                .step_by(2)
                .map(str::to_string)
                .collect::<Vec<_>>()
        })
        .collect()
}

#[test]
fn response_table_lists_every_name_the_library_accepts_and_nothing_else() {
    let names = documented_response_names(&doc());
    for (name, _) in lead_rubber::Response::NAMES {
        assert!(
            names.iter().any(|n| n == name),
            "`{name}` is accepted but not documented"
        );
    }
    for name in &names {
        let c = std::ffi::CString::new(name.as_str()).unwrap();
        // SAFETY: a NUL-terminated string.
        let id = unsafe { lrb::lrb_response_id(c.as_ptr()) };
        assert!(id >= 0, "`{name}` is documented but not accepted");
    }
}

/// The record lengths of a thesis preset: the four record kinds, the two fixed parts and
/// the two history blocks (springs of a set, grid cells).
fn thesis_lengths() -> [usize; 8] {
    let mut p = std::ptr::null_mut();
    // SAFETY: NUL-terminated name, valid out-pointer.
    let rc = unsafe { lrb::lrb_params_preset(c"thesis-lrb".as_ptr(), &mut p) };
    assert_eq!(rc, lrb::LRB_OK);
    let mut n = [0usize; 4];
    // SAFETY: live params, valid out-pointers.
    unsafe {
        assert_eq!(lrb::lrb_state_len(p, &mut n[0]), lrb::LRB_OK);
        assert_eq!(lrb::lrb_element2d_state_len(p, &mut n[1]), lrb::LRB_OK);
        assert_eq!(lrb::lrb_state3d_len(p, &mut n[2]), lrb::LRB_OK);
        assert_eq!(lrb::lrb_element3d_state_len(p, &mut n[3]), lrb::LRB_OK);
        lrb::lrb_params_free(p);
    }
    let (f2, f3) = (lrb::LRB_STATE_FIXED_LEN, lrb::LRB_STATE3D_FIXED_LEN);
    [n[0], n[1], n[2], n[3], f2, f3, n[0] - f2, n[2] - f3]
}

/// Every record length quoted for the thesis presets in `docs/ffi.md`, `docs/opensees.md`
/// and `include/lrb.h` is the library's (they once kept the 0.2 lengths 44/50/392/404):
/// each number above 12 (the nodal DOF counts) of a line that quotes a length for the
/// thesis presets is one of them, and the quoted lengths are all there.
#[test]
fn record_lengths_quoted_for_the_thesis_presets_are_the_librarys() {
    let [basic, two_d, three_d, el3d, ..] = thesis_lengths();
    let known = thesis_lengths();
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let ffi = doc();
    for file in ["docs/ffi.md", "docs/opensees.md", "include/lrb.h"] {
        let text = std::fs::read_to_string(root.join(file)).expect(file);
        for line in text
            .lines()
            .filter(|l| l.contains("for the thesis presets"))
        {
            let numbers = line
                .split(|c: char| !c.is_ascii_digit() && c != '.')
                .filter(|w| !w.is_empty() && !w.contains('.'))
                .filter_map(|w| w.parse::<usize>().ok())
                .filter(|&n| n > 12);
            for n in numbers {
                assert!(
                    known.contains(&n),
                    "{file}: {n} is no record length: {line}"
                );
            }
        }
    }
    for quoted in [
        format!("so {basic} doubles"),
        format!("{three_d}\n  doubles in all"),
        format!("{el3d} doubles for the thesis presets"),
        format!("({basic} basic, {two_d} 2-D, {el3d} 3-D for the thesis presets)"),
        format!("expected {basic} (the record length"),
    ] {
        assert!(ffi.contains(&quoted), "docs/ffi.md lacks {quoted:?}");
    }
    let header = std::fs::read_to_string(root.join("include/lrb.h")).unwrap();
    let quoted = format!("({basic}, {two_d} or {el3d} for the thesis presets)");
    assert!(header.contains(&quoted), "lrb.h lacks {quoted:?}");
}
