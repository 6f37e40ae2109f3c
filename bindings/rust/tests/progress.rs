//! Progress closures of describe and describe_batch: reported, cancelled, panics contained.
use std::panic;

use topomatch::{sys, Context, CreatureOptions, DescribeOptions, Mesh, MeshOptions};

fn creature(ctx: &Context, kind: i32, seed: u64) -> Mesh {
    let c = CreatureOptions {
        creature: kind,
        seed,
        resolution: 40.0,
        ..Default::default()
    };
    ctx.creature(&c, &MeshOptions::default()).expect("creature")
}

#[test]
fn describe_reports_rising_fractions_and_named_stages_and_gives_the_same_signature() {
    let ctx = Context::new().unwrap();
    let mesh = creature(&ctx, sys::TM_CREATURE_HAND, 1);
    let mut calls: Vec<(f64, String)> = Vec::new();
    let mut record = |fraction: f64, stage: &str| {
        calls.push((fraction, stage.to_string()));
        true
    };
    let with = mesh
        .describe_with_progress(&DescribeOptions::default(), Some(&mut record))
        .expect("describe");
    assert!(calls.len() >= 3, "only {} progress calls", calls.len());
    assert!(
        calls.windows(2).all(|w| w[0].0 <= w[1].0),
        "fractions go back: {:?}",
        calls
    );
    assert!(
        calls.iter().all(|(f, s)| (0.0..=1.0).contains(f) && !s.is_empty()),
        "{:?}",
        calls
    );
    let without = mesh.describe(&DescribeOptions::default()).unwrap();
    assert_eq!(with.serialize().unwrap(), without.serialize().unwrap());
}

#[test]
fn returning_false_cancels_describe() {
    let ctx = Context::new().unwrap();
    let mesh = creature(&ctx, sys::TM_CREATURE_HAND, 1);
    let mut calls = 0;
    let mut stop_at_second = |_: f64, _: &str| {
        calls += 1;
        calls < 2
    };
    let err = mesh
        .describe_with_progress(&DescribeOptions::default(), Some(&mut stop_at_second))
        .err()
        .expect("cancelled");
    assert_eq!(err.status, sys::TM_ERROR_CANCELLED, "{}", err);
    assert_eq!(calls, 2, "the library called on after the cancel");
    // The mesh and context are fine afterwards.
    assert!(mesh.describe(&DescribeOptions::default()).is_ok());
}

#[test]
fn a_panic_in_the_closure_cancels_the_call_and_resumes_after_it() {
    let ctx = Context::new().unwrap();
    let mesh = creature(&ctx, sys::TM_CREATURE_HAND, 1);
    let mut calls = 0;
    let result = panic::catch_unwind(panic::AssertUnwindSafe(|| {
        let mut boom = |_: f64, _: &str| -> bool {
            calls += 1;
            panic!("progress closure failed");
        };
        mesh.describe_with_progress(&DescribeOptions::default(), Some(&mut boom))
    }));
    let payload = result.err().expect("the panic resumes in Rust");
    assert_eq!(payload.downcast_ref::<&str>(), Some(&"progress closure failed"));
    assert_eq!(calls, 1, "the closure was called again after it panicked");
    // The library was cancelled cleanly: the same objects still work.
    assert!(mesh.describe(&DescribeOptions::default()).is_ok());
}

#[test]
fn describe_batch_reports_each_mesh_cancels_and_contains_panics() {
    let ctx = Context::new().unwrap();
    let meshes: Vec<Mesh> = (0..4)
        .map(|i| creature(&ctx, sys::TM_CREATURE_BIPED + i % 2, 1 + i as u64))
        .collect();
    let refs: Vec<&Mesh> = meshes.iter().collect();
    let o = DescribeOptions::default();

    let mut fractions = Vec::new();
    let mut record = |f: f64, stage: &str| {
        assert_eq!(stage, "describe");
        fractions.push(f);
        true
    };
    let sigs = ctx.describe_batch(&refs, &o, 2, Some(&mut record)).expect("batch");
    assert_eq!(sigs.len(), 4);
    assert_eq!(fractions.last().copied(), Some(1.0), "{:?}", fractions);
    assert!(fractions.windows(2).all(|w| w[0] <= w[1]), "{:?}", fractions);
    for (s, m) in sigs.iter().zip(&meshes) {
        assert_eq!(s.serialize().unwrap(), m.describe(&o).unwrap().serialize().unwrap());
    }

    let mut no = |_: f64, _: &str| false;
    let err = ctx
        .describe_batch(&refs, &o, 1, Some(&mut no))
        .err()
        .expect("cancelled");
    assert_eq!(err.status, sys::TM_ERROR_CANCELLED, "{}", err);

    let result = panic::catch_unwind(panic::AssertUnwindSafe(|| {
        let mut boom = |_: f64, _: &str| -> bool { panic!("batch closure failed") };
        ctx.describe_batch(&refs, &o, 2, Some(&mut boom))
    }));
    assert!(result.is_err(), "the panic resumes in Rust");
    assert_eq!(ctx.describe_batch(&refs, &o, 1, None).expect("batch").len(), 4);
}

#[test]
fn options_default_comes_from_the_sized_init() {
    let o = DescribeOptions::default();
    assert_eq!(o.struct_size as usize, std::mem::size_of::<DescribeOptions>());
    assert_eq!(o.kind, sys::TM_SIGNATURE_HEAT);
    assert_eq!(o.seed_count, 4);
    let b = topomatch::BatchOptions::default();
    assert_eq!(b.struct_size as usize, std::mem::size_of::<topomatch::BatchOptions>());
    // The raw call refuses a size below the first release's and writes nothing.
    let mut raw = [0xabu8; 64];
    let status = unsafe { sys::tm_mesh_options_init(raw.as_mut_ptr() as *mut sys::tm_mesh_options, 8) };
    assert_eq!(status, sys::TM_ERROR_INVALID_ARGUMENT);
    assert!(raw.iter().all(|&b| b == 0xab));
}
