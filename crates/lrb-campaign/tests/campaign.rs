//! Small campaigns on the 3-D sample building through the same code path as `lrb ida`:
//! the database does not depend on the number of threads, an interrupted campaign
//! resumed equals an uninterrupted one, shards merged equal the unsharded campaign, and
//! bad input is refused with the problem named and nothing written.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use lrb_campaign::im::{PeriodSource, period};
use lrb_campaign::merge::merge;
use lrb_campaign::runner::{Campaign, Event, ImChoice, Setup, execute};
use lrb_campaign::schedule::{HuntFill, Schedule};
use lrb_campaign::shard::Shard;
use lrb_campaign::store::{Settings, Status, Store};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A fresh scratch directory for one test.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("lrb-campaign-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The 3-D sample with its [collapse] table replaced (a 200 mm isolator limit, so that
/// short runs collapse at moderate levels), written into `dir`.
fn model_file(dir: &Path, extra: &str) -> PathBuf {
    let params = repo().join("docs/examples/full-scale-lrb.toml");
    let sample = std::fs::read_to_string(repo().join("docs/examples/building-3d.toml")).unwrap();
    let (a, b) = (
        sample.find("[collapse]").unwrap(),
        sample.find("[analysis]").unwrap(),
    );
    let text = format!("{}{}", &sample[..a], &sample[b..]).replace(
        "params = \"full-scale-lrb.toml\"",
        &format!("params = {:?}", params.display().to_string()),
    );
    let path = dir.join("model.toml");
    std::fs::write(
        &path,
        format!(
            "{text}\n[collapse]\nisolator_displacement = 200.0\nstorey_drift_ratio = 0.02\n{extra}"
        ),
    )
    .unwrap();
    path
}

fn setup(model: &Path, records: &[&str], schedule: Schedule, shard: Option<Shard>) -> Setup {
    Setup {
        model: model.to_path_buf(),
        records: records.iter().map(|s| s.to_string()).collect(),
        records_dir: None,
        im: ImChoice::Sa(PeriodSource::PostYield),
        schedule,
        settings: Settings {
            duration: Some(6.0),
            dt: None,
        },
        shard,
    }
}

fn levels() -> Schedule {
    Schedule::Levels {
        levels: vec![0.1, 0.25, 0.45],
    }
}

fn hunt() -> Schedule {
    Schedule::HuntFill(HuntFill {
        start: 0.1,
        step: 0.15,
        increment: 0.1,
        resolution: 0.05,
        budget: 4,
        max: None,
    })
}

/// Runs `setup` into `db` on `jobs` threads; `stop_after` runs, a stop is requested.
fn campaign(setup: &Setup, db: &Path, jobs: usize, stop_after: Option<usize>) -> (bool, usize) {
    let c = Campaign::prepare(setup).unwrap();
    c.preflight().unwrap();
    let (mut store, _) = Store::open_for_run(db, &c.meta, false).unwrap();
    let stop = AtomicBool::new(false);
    let mut n = 0;
    let e = execute(&c, &mut store, jobs, &stop, &mut |e| {
        if let Event::Run(_) = e {
            n += 1;
            if stop_after.is_some_and(|k| n >= k) {
                stop.store(true, Ordering::SeqCst);
            }
        }
    })
    .unwrap();
    (e.interrupted, store.count().unwrap())
}

fn dump(db: &Path) -> String {
    Store::open(db).unwrap().dump(false).unwrap()
}

/// 2 records x 3 levels on 1 and on 2 threads: the same rows (timing aside), a mix of
/// survived and collapsed runs, each collapse ended by its criterion.
#[test]
fn small_campaign_gives_the_same_database_on_one_and_two_threads() {
    let d = scratch("threads");
    let m = model_file(&d, "");
    let s = setup(&m, &["FF01", "FF02"], levels(), None);
    assert_eq!(campaign(&s, &d.join("one.sqlite"), 1, None), (false, 6));
    assert_eq!(campaign(&s, &d.join("two.sqlite"), 2, None), (false, 6));
    assert_eq!(dump(&d.join("one.sqlite")), dump(&d.join("two.sqlite")));
    let rows = Store::open(&d.join("one.sqlite")).unwrap().runs().unwrap();
    let status = |s: Status| rows.iter().filter(|r| r.status == s).count();
    assert!(
        status(Status::Survived) > 0 && status(Status::Collapsed) > 0,
        "{rows:?}"
    );
    for r in rows.iter().filter(|r| r.status == Status::Collapsed) {
        let by = r.ended_by.as_deref().unwrap();
        let hit = r.limits.iter().find(|l| l.criterion == by).unwrap();
        assert!(hit.time <= r.end_time && r.end_time < 6.0, "{r:?}");
        assert!(r.peaks.isolator_displacement >= 200.0 || by != "isolator_displacement");
    }
    // Re-running finds everything done.
    assert_eq!(campaign(&s, &d.join("one.sqlite"), 2, None), (false, 6));
}

/// Stopped after two runs (as Ctrl-C does), then resumed: the database equals the
/// uninterrupted one.
#[test]
fn an_interrupted_campaign_resumed_equals_an_uninterrupted_one() {
    let d = scratch("resume");
    let m = model_file(&d, "");
    let s = setup(&m, &["FF01", "FF02"], hunt(), None);
    let full = d.join("full.sqlite");
    let (_, n) = campaign(&s, &full, 2, None);
    let part = d.join("part.sqlite");
    let (interrupted, kept) = campaign(&s, &part, 2, Some(2));
    assert!(interrupted);
    assert!((2..n).contains(&kept), "kept {kept} of {n}");
    assert_eq!(campaign(&s, &part, 1, None), (false, n));
    assert_eq!(dump(&part), dump(&full));
}

/// Hunt-and-fill on three records in shards 1/3, 2/3, 3/3, merged: the unsharded
/// database's rows; a missing or duplicated shard is refused.
#[test]
fn three_shards_merged_equal_the_unsharded_campaign() {
    let d = scratch("shards");
    let m = model_file(&d, "");
    let recs = ["FF01", "FF02", "FF11"];
    let whole = d.join("whole.sqlite");
    campaign(&setup(&m, &recs, hunt(), None), &whole, 2, None);
    let parts: Vec<PathBuf> = (1..=3)
        .map(|k| {
            let p = d.join(format!("shard{k}.sqlite"));
            let shard = Some(Shard { index: k, count: 3 });
            let (_, n) = campaign(&setup(&m, &recs, hunt(), shard), &p, 1, None);
            assert!(n > 0, "each shard gets one record");
            p
        })
        .collect();
    let e = merge(&parts[..2], &d.join("bad.sqlite"), false).unwrap_err();
    assert!(e.to_string().contains("missing shard(s): 3/3"), "{e}");
    let twice = [parts[0].clone(), parts[0].clone(), parts[2].clone()];
    let e = merge(&twice, &d.join("bad.sqlite"), false).unwrap_err();
    assert!(e.to_string().contains("given twice"), "{e}");
    assert!(!d.join("bad.sqlite").exists());
    let merged = d.join("merged.sqlite");
    let m = merge(&parts, &merged, false).unwrap();
    assert_eq!((m.shards, m.records), (3, 3));
    assert_eq!(dump(&merged), dump(&whole));
    let e = merge(&parts, &merged, false).unwrap_err();
    assert!(e.to_string().contains("nothing was overwritten"), "{e}");
}

/// A changed model file is refused (the database untouched) unless forced; another
/// intensity measure always.
#[test]
fn a_database_of_another_model_or_measure_is_refused() {
    let d = scratch("refuse");
    let m = model_file(&d, "");
    let db = d.join("ida.sqlite");
    let s = setup(&m, &["FF01"], Schedule::Levels { levels: vec![0.1] }, None);
    campaign(&s, &db, 1, None);
    let before = std::fs::read(&db).unwrap();
    model_file(&d, "past_critical = true\n");
    let c = Campaign::prepare(&s).unwrap();
    let e = Store::open_for_run(&db, &c.meta, false)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("the model changed") && e.contains("--force-model-change"),
        "{e}"
    );
    assert_eq!(std::fs::read(&db).unwrap(), before, "nothing written");
    let other = Setup {
        im: ImChoice::Scale,
        ..s.clone()
    };
    let c2 = Campaign::prepare(&other).unwrap();
    let e = Store::open_for_run(&db, &c2.meta, true)
        .unwrap_err()
        .to_string();
    assert!(e.contains("intensity measure"), "{e}");
    let (_, opened) = Store::open_for_run(&db, &c.meta, true).unwrap();
    assert_eq!((opened.discarded, opened.existing), (1, 0));
}

#[test]
fn bad_inputs_name_the_problem() {
    let d = scratch("bad");
    let m = model_file(&d, "");
    let err = |s: Setup| Campaign::prepare(&s).unwrap_err().to_string();
    let e = err(setup(&m, &["FF01a", "FF02"], levels(), None));
    assert!(e.contains("unpaired: FF01"), "{e}");
    let e = err(setup(&m, &["FF77"], levels(), None));
    assert!(e.contains("FF77"), "{e}");
    let mut s = setup(&m, &["FF01"], levels(), None);
    s.im = ImChoice::Sa(PeriodSource::Given(-1.0));
    assert!(err(s.clone()).contains("--period -1"));
    s.im = ImChoice::Sa(PeriodSource::Effective { displacement: 0.0 });
    assert!(err(s.clone()).contains("--design-displacement 0"));
    s.model = d.join("missing.toml");
    assert!(err(s).contains("missing.toml"));
    // A model whose bearings have no stiffness cannot supply the period of Sa(T).
    let mut model = lrb_solver::Model::from_file(&m).unwrap();
    let (t, _) = period(&model, PeriodSource::PostYield).unwrap();
    assert!((t - 2.4736).abs() < 1e-4, "{t}");
    for b in &mut model.bearings {
        b.qd_kd = (0.0, 0.0);
    }
    let e = period(&model, PeriodSource::PostYield)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("needs a period") && e.contains("--period"),
        "{e}"
    );
}
