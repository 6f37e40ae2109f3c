//! The safe wrapper against the real library (TOPOMATCH_LIB_DIR at build time).
use std::sync::{Arc, Mutex};
use std::thread;

use topomatch::{
    sys, Context, CreatureOptions, DescribeOptions, DistanceOptions, Format, Geodesic, HeatDescribeOptions,
    IndexOptions, KindOptions, Mesh, MeshOptions, Signature,
};

const TETRA_OFF: &[u8] = b"OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
const CUBE: [[f32; 3]; 8] = [
    [0., 0., 0.],
    [1., 0., 0.],
    [1., 1., 0.],
    [0., 1., 0.],
    [0., 0., 1.],
    [1., 0., 1.],
    [1., 1., 1.],
    [0., 1., 1.],
];
const CUBE_TRIANGLES: [u32; 36] = [
    0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7, 0, 1, 5, 0, 5, 4, 1, 2, 6, 1, 6, 5, 2, 3, 7, 2, 7, 6, 3, 0, 4, 3, 4, 7,
];

fn creature(ctx: &Context, kind: i32, seed: u64) -> Mesh {
    let c = CreatureOptions {
        creature: kind,
        seed,
        resolution: 48.0,
        ..Default::default()
    };
    ctx.creature(&c, &MeshOptions::default()).expect("creature")
}

fn assert_send_sync<T: Send + Sync>() {}

#[test]
fn handles_are_send_and_sync_as_the_header_allows() {
    assert_send_sync::<Context>();
    assert_send_sync::<Mesh>();
    assert_send_sync::<Signature>();
}

#[test]
fn version_matches_the_declarations() {
    assert_eq!(
        topomatch::version(),
        (
            sys::TOPOMATCH_VERSION_MAJOR,
            sys::TOPOMATCH_VERSION_MINOR,
            sys::TOPOMATCH_VERSION_PATCH
        )
    );
    assert_eq!(topomatch::version_string(), "0.6.0");
    assert_eq!(topomatch::status_string(sys::TM_ERROR_TRUNCATED), "TM_ERROR_TRUNCATED");
}

#[test]
fn mesh_from_bytes_has_the_tetrahedrons_counts() {
    let ctx = Context::new().unwrap();
    let m = ctx
        .mesh_from_bytes(TETRA_OFF, Format::Off, &MeshOptions::default())
        .unwrap();
    let info = m.info().unwrap();
    assert_eq!(
        (info.vertex_count, info.face_count, info.edge_count, info.genus),
        (4, 4, 6, 0)
    );
    assert!((info.surface_area - (1.5 + 3f64.sqrt() / 2.0)).abs() < 1e-12);
    let mut p = m.positions().unwrap();
    p.sort_by(|a, b| a.partial_cmp(b).unwrap());
    assert_eq!(p, vec![[0., 0., 0.], [0., 0., 1.], [0., 1., 0.], [1., 0., 0.]]);
    assert_eq!(m.indices().unwrap().len(), 4);
}

#[test]
fn create_mesh_reads_an_interleaved_vertex_buffer() {
    let ctx = Context::new().unwrap();
    // position + normal per vertex, stride 6 floats; the normals must be ignored
    let mut vb = Vec::new();
    for p in CUBE.iter() {
        vb.extend_from_slice(p);
        vb.extend_from_slice(&[7.0, 7.0, 7.0]);
    }
    let a = ctx
        .create_mesh(&vb, 6, &CUBE_TRIANGLES, &MeshOptions::default())
        .unwrap();
    let flat: Vec<f32> = CUBE.iter().flatten().copied().collect();
    let b = ctx
        .create_mesh(&flat, 3, &CUBE_TRIANGLES, &MeshOptions::default())
        .unwrap();
    let flat64: Vec<f64> = flat.iter().map(|&x| x as f64).collect();
    let c = ctx
        .create_mesh_f64(&flat64, 3, &CUBE_TRIANGLES, &MeshOptions::default())
        .unwrap();
    assert_eq!(a.positions().unwrap(), b.positions().unwrap());
    assert_eq!(a.positions().unwrap(), c.positions().unwrap());
    let info = a.info().unwrap();
    assert_eq!((info.vertex_count, info.face_count, info.genus), (8, 12, 0));
    assert!((info.surface_area - 6.0).abs() < 1e-9);
}

#[test]
fn bad_input_is_an_error_with_status_and_message() {
    let ctx = Context::new().unwrap();
    let e = ctx
        .mesh_from_bytes(b"OFF\n", Format::Off, &MeshOptions::default())
        .err()
        .unwrap();
    assert_eq!(e.status, sys::TM_ERROR_TRUNCATED);
    assert!(e.message.contains("line 1"), "{}", e);
    assert!(e.to_string().starts_with("TM_ERROR_TRUNCATED: "));
    let flat: Vec<f32> = CUBE.iter().flatten().copied().collect();
    let e = ctx
        .create_mesh(&flat, 3, &[0, 1, 8], &MeshOptions::default())
        .err()
        .unwrap();
    assert_eq!(e.status, sys::TM_ERROR_OUT_OF_RANGE);
    let e = ctx
        .create_mesh(&flat, 3, &[0, 1, 2, 3], &MeshOptions::default())
        .err()
        .unwrap();
    assert_eq!(e.status, sys::TM_ERROR_INVALID_ARGUMENT);
    let e = ctx
        .create_mesh(&flat, 2, &[0, 1, 2], &MeshOptions::default())
        .err()
        .unwrap();
    assert_eq!(e.status, sys::TM_ERROR_INVALID_ARGUMENT);
    let mut nan = flat.clone();
    nan[4] = f32::NAN;
    let e = ctx
        .create_mesh(&nan, 3, &CUBE_TRIANGLES, &MeshOptions::default())
        .err()
        .unwrap();
    assert_eq!(e.status, sys::TM_ERROR_NON_FINITE);
    let e = ctx
        .load_mesh("/nonexistent/x.off", &MeshOptions::default())
        .err()
        .unwrap();
    assert_eq!(e.status, sys::TM_ERROR_IO);
    assert!(e.message.contains("x.off"), "{}", e);
    let e = ctx.load_mesh("a\0b.off", &MeshOptions::default()).err().unwrap();
    assert_eq!(e.status, sys::TM_ERROR_INVALID_ARGUMENT);
    let small = MeshOptions {
        max_faces: 2,
        ..Default::default()
    };
    let e = ctx.mesh_from_bytes(TETRA_OFF, Format::Auto, &small).err().unwrap();
    assert_eq!(e.status, sys::TM_ERROR_LIMIT_EXCEEDED);
}

#[test]
fn same_class_is_nearer_and_the_flow_realises_the_distance() {
    let ctx = Context::new().unwrap();
    assert_eq!(DescribeOptions::default().kind, topomatch::KIND_HEAT); // the library's default kind
    // BDLA: the kind with a flow.
    let d = DescribeOptions { kind: topomatch::KIND_BDLA, ..DescribeOptions::default() };
    let a = creature(&ctx, sys::TM_CREATURE_BIPED, 1).describe(&d).unwrap();
    let b = creature(&ctx, sys::TM_CREATURE_BIPED, 2).describe(&d).unwrap();
    let t = creature(&ctx, sys::TM_CREATURE_TABLE, 1).describe(&d).unwrap();
    assert_eq!(a.kind().unwrap(), topomatch::KIND_BDLA);
    let same = a.distance(&b, None).unwrap();
    let other = a.distance(&t, None).unwrap();
    assert!(0.0 < same && same < other, "{} {}", same, other);
    assert!((b.distance(&a, None).unwrap() - same).abs() < 1e-12);
    let (dist, flow) = a.match_with(&b, None).unwrap();
    assert!((dist - same).abs() < 1e-12);
    let mass: f64 = flow.iter().map(|f| f.mass).sum();
    let cost: f64 = flow.iter().map(|f| f.mass * f.cost).sum();
    assert!((mass - 1.0).abs() < 1e-9 && (cost - dist).abs() < 1e-9 * dist.max(1.0));
    let na = a.feature_count().unwrap() as u32;
    assert!(flow.iter().all(|f| f.from < na));
    let bad = DistanceOptions {
        w_geodesic: 2.0,
        ..Default::default()
    };
    assert_eq!(
        a.distance(&b, Some(&bad)).err().unwrap().status,
        sys::TM_ERROR_INVALID_ARGUMENT
    );
}

#[test]
fn heat_kind_adds_the_weighted_spectrum_term() {
    let ctx = Context::new().unwrap();
    let d = DescribeOptions {
        kind: topomatch::KIND_HEAT,
        ..Default::default()
    };
    let a = creature(&ctx, sys::TM_CREATURE_BIPED, 1).describe(&d).unwrap();
    let b = creature(&ctx, sys::TM_CREATURE_BIPED, 2).describe(&d).unwrap();
    assert_eq!(a.kind().unwrap(), topomatch::KIND_HEAT);
    let defaults = DistanceOptions::default();
    assert_eq!(defaults.heat_spectrum_weight, 0.008);
    let with_spectrum = a.distance(&b, None).unwrap();
    let quantiles_only = DistanceOptions {
        heat_spectrum_weight: 0.0,
        ..Default::default()
    };
    let quantiles = a.distance(&b, Some(&quantiles_only)).unwrap();
    assert!(0.0 < quantiles && quantiles < with_spectrum, "{} {}", quantiles, with_spectrum);
    let bad = DistanceOptions {
        heat_spectrum_weight: -1.0,
        ..Default::default()
    };
    assert_eq!(
        a.distance(&b, Some(&bad)).err().unwrap().status,
        sys::TM_ERROR_INVALID_ARGUMENT
    );
}

#[test]
fn features_regions_and_serialisation() {
    let ctx = Context::new().unwrap();
    let mesh = creature(&ctx, sys::TM_CREATURE_QUADRUPED, 3);
    let s = mesh.describe(&DescribeOptions { kind: topomatch::KIND_BDLA, ..DescribeOptions::default() }).unwrap();
    let features = s.features().unwrap();
    assert!(features.len() >= 5);
    let w: f64 = features.iter().map(|f| f.weight).sum();
    assert!((w - 1.0).abs() < 1e-9);
    let regions = s.vertex_regions().unwrap();
    assert_eq!(regions.len(), mesh.vertex_count().unwrap());
    for f in features.iter().filter(|f| f.kind == sys::TM_FEATURE_POINT) {
        assert_eq!(regions[f.vertex as usize], f.region);
    }
    let bytes = s.serialize().unwrap();
    let back = ctx.signature_from_bytes(&bytes).unwrap();
    assert_eq!(back.serialize().unwrap(), bytes);
    assert!(back.distance(&s, None).unwrap().abs() < 1e-12);
    assert_eq!(
        back.vertex_regions().err().unwrap().status,
        sys::TM_ERROR_INVALID_ARGUMENT
    );
    let mut bad = bytes.clone();
    let mid = bad.len() / 2;
    bad[mid] ^= 0x40;
    assert_eq!(
        ctx.signature_from_bytes(&bad).err().unwrap().status,
        sys::TM_ERROR_CORRUPT_DATA
    );
    let dir = std::env::temp_dir().join(format!("topomatch-rs-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("q.tms");
    s.save(&path).unwrap();
    assert_eq!(ctx.load_signature(&path).unwrap().serialize().unwrap(), bytes);
    mesh.save(dir.join("q.ply"), Format::Auto, true).unwrap();
    let again = ctx.load_mesh(dir.join("q.ply"), &MeshOptions::default()).unwrap();
    assert_eq!(again.info().unwrap().face_count, mesh.info().unwrap().face_count);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn geodesics_agree_with_the_farthest_pair() {
    let ctx = Context::new().unwrap();
    let m = creature(&ctx, sys::TM_CREATURE_SNAKE, 3);
    let ([v0, v1], d) = m.farthest_pair().unwrap();
    let edge = m.geodesic_distance(&[v0], Geodesic::Dijkstra).unwrap();
    assert_eq!(edge[v0 as usize], 0.0);
    assert!((edge[v1 as usize] - d).abs() < 1e-9 * d);
    let fm = m.geodesic_distance(&[v0], Geodesic::FastMarching).unwrap();
    assert!(fm[v1 as usize] > 0.85 * d && fm[v1 as usize] <= d);
    let g = m.integral_geodesic(&[v0, v1], Geodesic::FastMarching).unwrap();
    let c = m.surface_centre(Geodesic::FastMarching, false).unwrap();
    assert!(c.integral_geodesic <= g[0].min(g[1]) + 1e-12);
    let e = m.geodesic_distance(&[u32::MAX], Geodesic::Dijkstra).err().unwrap();
    assert_eq!(e.status, sys::TM_ERROR_OUT_OF_RANGE);
}

#[test]
fn objects_keep_their_context_alive_in_any_drop_order() {
    let (mesh, sig) = {
        let ctx = Context::new().unwrap();
        let m = ctx
            .mesh_from_bytes(TETRA_OFF, Format::Off, &MeshOptions::default())
            .unwrap();
        let s = creature(&ctx, sys::TM_CREATURE_HAND, 1)
            .describe(&DescribeOptions::default())
            .unwrap();
        (m, s)
    }; // the Context value is gone; the C context lives on in mesh and sig
    assert_eq!(mesh.info().unwrap().face_count, 4);
    assert!(sig.distance(&sig, None).unwrap().abs() < 1e-12);
    // and errors still read the last message from that context
    let e = mesh.geodesic_distance(&[9], Geodesic::Dijkstra).err().unwrap();
    assert_eq!(e.status, sys::TM_ERROR_OUT_OF_RANGE);
    assert!(e.message.contains("source"), "{}", e);
    drop(mesh);
    drop(sig);
}

#[test]
fn a_shared_context_keeps_each_threads_last_error() {
    let ctx = Context::new().unwrap();
    let failures = Arc::new(Mutex::new(Vec::new()));
    let cases: [(&'static [u8], i32, &'static str); 2] = [
        (b"OFF\n", sys::TM_ERROR_TRUNCATED, "line 1"),
        (
            b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n",
            sys::TM_ERROR_OUT_OF_RANGE,
            "7",
        ),
    ];
    let handles: Vec<_> = cases
        .iter()
        .map(|&(data, status, needle)| {
            let ctx = ctx.clone();
            let failures = failures.clone();
            thread::spawn(move || {
                for _ in 0..50 {
                    match ctx.mesh_from_bytes(data, Format::Off, &MeshOptions::default()) {
                        Ok(_) => failures.lock().unwrap().push("no error".to_string()),
                        Err(e) if e.status != status || !e.message.contains(needle) => {
                            failures.lock().unwrap().push(e.to_string())
                        }
                        Err(_) => {}
                    }
                }
            })
        })
        .collect();
    for h in handles {
        h.join().unwrap();
    }
    assert!(failures.lock().unwrap().is_empty(), "{:?}", failures.lock().unwrap());
}

#[test]
fn meshes_are_described_from_many_threads_identically() {
    let ctx = Context::new().unwrap();
    let mesh = Arc::new(creature(&ctx, sys::TM_CREATURE_OCTOPUS, 2));
    let want = mesh.describe(&DescribeOptions::default()).unwrap().serialize().unwrap();
    let handles: Vec<_> = (0..2)
        .map(|_| {
            let mesh = mesh.clone();
            thread::spawn(move || mesh.describe(&DescribeOptions::default()).unwrap().serialize().unwrap())
        })
        .collect();
    for h in handles {
        assert_eq!(h.join().unwrap(), want);
    }
}

#[test]
fn the_log_callback_hears_errors_and_survives_a_panic() {
    let heard = Arc::new(Mutex::new(Vec::<(i32, String)>::new()));
    let h = heard.clone();
    let ctx = Context::with_log(sys::TM_LOG_ERROR, move |level, msg| {
        h.lock().unwrap().push((level, msg.to_string()));
        panic!("a host's callback panics");
    })
    .unwrap();
    let e = ctx
        .mesh_from_bytes(b"OFF\n", Format::Off, &MeshOptions::default())
        .err()
        .unwrap();
    assert_eq!(e.status, sys::TM_ERROR_TRUNCATED);
    let heard = heard.lock().unwrap();
    assert_eq!(heard.len(), 1);
    assert_eq!(heard[0].0, sys::TM_LOG_ERROR);
    assert!(heard[0].1.contains("TM_ERROR_TRUNCATED"), "{}", heard[0].1);
}

#[test]
fn capabilities_list_every_kind_with_its_formats() {
    let caps = topomatch::capabilities().unwrap();
    assert_eq!(caps.version, topomatch::version());
    let names: Vec<&str> = caps.kinds.iter().map(|k| k.name).collect();
    assert_eq!(names, ["bdla", "d2", "mlsd", "strings", "mrg", "fused", "heat", "treesha"]);
    let treesha = topomatch::signature_kind_info(topomatch::KIND_TREESHA).unwrap();
    assert!(treesha.is_metric && treesha.indexable && !treesha.has_correspondence);
    let heat = topomatch::signature_kind_info(sys::TM_SIGNATURE_HEAT).unwrap();
    assert!(heat.is_metric && !heat.has_features && !heat.has_correspondence);
    assert_eq!(heat.format_version, 3);
    assert_eq!(heat.format_versions_read, [1, 3]);
    let bdla = &caps.kinds[0];
    assert_eq!(bdla.kind, sys::TM_SIGNATURE_BDLA);
    assert!(bdla.is_metric && bdla.indexable && bdla.has_features);
    assert!(caps.signature_format_version >= 3 && caps.index_format_version >= 1);
    let e = topomatch::signature_kind_info(99).unwrap_err();
    assert_eq!(e.status, sys::TM_ERROR_INVALID_ARGUMENT);
    assert!(e.message.contains("tm_signature_kind"), "{}", e.message);
}

fn u32_at(bytes: &[u8], at: usize) -> u32 {
    u32::from_le_bytes(bytes[at..at + 4].try_into().unwrap())
}

#[test]
fn heat_options_reach_the_descriptor_through_the_chained_link() {
    let ctx = Context::new().unwrap();
    let c = CreatureOptions {
        creature: sys::TM_CREATURE_HAND,
        resolution: 40.0,
        ..Default::default()
    };
    let m = ctx.creature(&c, &MeshOptions::default()).unwrap();
    let o = DescribeOptions {
        kind: topomatch::KIND_HEAT,
        ..Default::default()
    };
    assert!(o.next.is_null());
    let d = HeatDescribeOptions::default();
    assert_eq!(d.struct_size as usize, std::mem::size_of::<HeatDescribeOptions>());
    assert_eq!(d.r#type, sys::TM_OPTIONS_HEAT_DESCRIBE);
    assert!(d.next.is_null());
    assert_eq!((d.eigenpairs, d.times, d.quantiles, d.spectrum), (60, 7, 10, 20));

    let heat = HeatDescribeOptions {
        times: 4,
        quantiles: 5,
        spectrum: 12,
        ..Default::default()
    };
    let kinds = KindOptions::default().with_heat(heat);
    let raw = m.describe_with(&o, &kinds, None).unwrap().serialize().unwrap();
    // The saved heat form: kind, quantiles, times at offsets 8, 12, 16, the spectrum count at 24.
    assert_eq!(
        (u32_at(&raw, 8), u32_at(&raw, 12), u32_at(&raw, 16), u32_at(&raw, 24)),
        (sys::TM_SIGNATURE_HEAT as u32, 5, 4, 12)
    );

    // The library's defaults given explicitly change nothing.
    let plain = m.describe(&o).unwrap().serialize().unwrap();
    let defaults = KindOptions::default().with_heat(d);
    assert_eq!(
        m.describe_with(&o, &defaults, None).unwrap().serialize().unwrap(),
        plain
    );

    // The wrapper never passes on a raw `next`, the options' or the link's own (safe code may set them).
    let stray = DescribeOptions {
        next: 16 as *const std::os::raw::c_void,
        ..o
    };
    assert_eq!(m.describe(&stray).unwrap().serialize().unwrap(), plain);
    let stray_link = KindOptions::default().with_heat(HeatDescribeOptions {
        next: 16 as *const std::os::raw::c_void,
        ..heat
    });
    assert_eq!(
        m.describe_with(&o, &stray_link, None).unwrap().serialize().unwrap(),
        raw
    );

    // A bad value is the library's error and message.
    let bad = KindOptions::default().with_heat(HeatDescribeOptions {
        times: 0,
        ..Default::default()
    });
    let e = m.describe_with(&o, &bad, None).err().unwrap();
    assert_eq!(e.status, sys::TM_ERROR_INVALID_ARGUMENT);
    assert!(e.message.contains("times must be in [1, 64]"), "{}", e.message);

    // The batch and the index's query_mesh chain it too.
    let batch = ctx.describe_batch_with(&[&m, &m], &o, &kinds, 1, None).unwrap();
    assert_eq!(batch[1].serialize().unwrap(), raw);
    let e = ctx.describe_batch_with(&[&m], &o, &bad, 1, None).err().unwrap();
    assert!(e.message.contains("times must be in [1, 64]"), "{}", e.message);
    let index = ctx.index(&IndexOptions::default()).unwrap();
    index.add(1, &m.describe(&o).unwrap()).unwrap();
    let (hits, _) = index.query_mesh_with(&m, &o, &defaults, 1).unwrap();
    assert_eq!((hits.len(), hits[0].id, hits[0].distance), (1, 1, 0.0));
    let e = index.query_mesh_with(&m, &o, &bad, 1).err().unwrap();
    assert!(e.message.contains("times must be in [1, 64]"), "{}", e.message);
}
