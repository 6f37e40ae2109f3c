//! The per-kind links (0.5.0) through the safe wrapper: the describe links in `KindOptions`, the
//! distance links in `KindDistanceOptions`, each giving what the shared field of the same meaning
//! gives, and the library's refusals as errors.
use topomatch::{
    sys, BdlaDescribeOptions, Context, CreatureOptions, D2DescribeOptions, DescribeOptions, DistanceOptions,
    FusedDistanceOptions, HeatDistanceOptions, IndexOptions, KindDistanceOptions, KindOptions, Mesh, MeshOptions,
    MlsdDescribeOptions, MlsdDistanceOptions, MrgDescribeOptions, MrgDistanceOptions, StringsDescribeOptions,
    StringsDistanceOptions,
};

fn hand(ctx: &Context, seed: u64) -> Mesh {
    let c = CreatureOptions {
        creature: sys::TM_CREATURE_HAND,
        resolution: 40.0,
        seed,
        ..Default::default()
    };
    ctx.creature(&c, &MeshOptions::default()).unwrap()
}

fn describe(kind: i32) -> DescribeOptions {
    DescribeOptions {
        kind,
        strings_sdf_rays: 8,
        strings_base_vertices: 32,
        ..Default::default()
    }
}

#[test]
fn link_defaults_are_the_shared_structs() {
    let d = DescribeOptions::default();
    let b = BdlaDescribeOptions::default();
    assert_eq!(b.r#type, sys::TM_OPTIONS_BDLA_DESCRIBE);
    assert!(b.next.is_null());
    assert_eq!(b.struct_size as usize, std::mem::size_of::<BdlaDescribeOptions>());
    assert_eq!(
        (b.seed_count, b.normal_angle_threshold_deg),
        (d.seed_count, d.normal_angle_threshold_deg)
    );
    assert_eq!((b.min_final_fraction, b.distances), (0.3, sys::TM_GEODESIC_DIJKSTRA));
    let d2 = D2DescribeOptions::default();
    assert_eq!(
        (d2.sample_pairs, d2.bins, d2.seed),
        (d.d2_sample_pairs, d.d2_bins, d.d2_seed)
    );
    let m = MlsdDescribeOptions::default();
    assert_eq!((m.min_branch_fraction, m.centre_samples, m.noise_filter), (0.05, 24, 1));
    let s = StringsDescribeOptions::default();
    assert_eq!(
        (s.sdf_rays, s.base_vertices, s.tip_radius_factor),
        (d.strings_sdf_rays, d.strings_base_vertices, 3.0)
    );
    let r = MrgDescribeOptions::default();
    assert_eq!((r.resolution, r.base_vertices), (d.mrg_resolution, d.mrg_base_vertices));

    let t = DistanceOptions::default();
    assert!(t.next.is_null());
    assert_eq!(HeatDistanceOptions::default().spectrum_weight, t.heat_spectrum_weight);
    let f = FusedDistanceOptions::default();
    assert_eq!(
        (f.strings_weight, f.heat_exponent),
        (t.fused_strings_weight, t.fused_heat_exponent)
    );
    let ml = MlsdDistanceOptions::default();
    assert_eq!((ml.w_t, ml.w_s), (t.mlsd_w_t, t.mlsd_w_s));
    assert_eq!(StringsDistanceOptions::default().alpha, t.strings_alpha);
    assert_eq!(MrgDistanceOptions::default().weight, t.mrg_weight);
    assert_eq!(MrgDistanceOptions::default().r#type, sys::TM_OPTIONS_MRG_DISTANCE);
}

#[test]
fn describe_links_give_what_the_shared_fields_give() {
    let ctx = Context::new().unwrap();
    let m = hand(&ctx, 1);
    let o = describe(topomatch::KIND_BDLA);
    let plain = m.describe(&o).unwrap().serialize().unwrap();
    let shared = m
        .describe(&DescribeOptions { seed_count: 3, ..o })
        .unwrap()
        .serialize()
        .unwrap();
    assert_ne!(shared, plain);
    // The link's type and next are the wrapper's: stray values are overwritten.
    let bdla = BdlaDescribeOptions {
        seed_count: 3,
        r#type: 99,
        next: 16 as *const std::os::raw::c_void,
        ..Default::default()
    };
    let kinds = KindOptions::default().with_bdla(bdla);
    assert_eq!(m.describe_with(&o, &kinds, None).unwrap().serialize().unwrap(), shared);

    let o = describe(topomatch::KIND_D2);
    let shared = m
        .describe(&DescribeOptions { d2_bins: 32, ..o })
        .unwrap()
        .serialize()
        .unwrap();
    let kinds = KindOptions::default().with_d2(D2DescribeOptions {
        bins: 32,
        ..Default::default()
    });
    assert_eq!(m.describe_with(&o, &kinds, None).unwrap().serialize().unwrap(), shared);

    let o = describe(topomatch::KIND_MRG);
    let shared = m
        .describe(&DescribeOptions { mrg_resolution: 4, ..o })
        .unwrap()
        .serialize()
        .unwrap();
    let kinds = KindOptions::default().with_mrg(MrgDescribeOptions {
        resolution: 4,
        ..Default::default()
    });
    assert_eq!(m.describe_with(&o, &kinds, None).unwrap().serialize().unwrap(), shared);

    // A new parameter changes the signature; several links chain at once; a bad one is refused.
    let o = describe(topomatch::KIND_MLSD);
    let plain = m.describe(&o).unwrap().serialize().unwrap();
    let kinds = KindOptions::default()
        .with_mlsd(MlsdDescribeOptions {
            min_branch_fraction: 0.0,
            ..Default::default()
        })
        .with_strings(StringsDescribeOptions {
            sdf_rays: 8,
            base_vertices: 32,
            ..Default::default()
        });
    assert_ne!(m.describe_with(&o, &kinds, None).unwrap().serialize().unwrap(), plain);
    let bad = KindOptions::default().with_strings(StringsDescribeOptions {
        tip_radius_factor: 0.0,
        ..Default::default()
    });
    let e = m.describe_with(&o, &bad, None).err().unwrap();
    assert_eq!(e.status, sys::TM_ERROR_INVALID_ARGUMENT);
    assert!(e.message.contains("tm_strings_describe_options"), "{}", e.message);
    assert!(e.message.contains("tip_radius_factor"), "{}", e.message);
}

#[test]
fn distance_links_give_what_the_shared_fields_give() {
    let ctx = Context::new().unwrap();
    let (m1, m2) = (hand(&ctx, 1), hand(&ctx, 7));
    let o = describe(topomatch::KIND_MLSD);
    let (a, b) = (m1.describe(&o).unwrap(), m2.describe(&o).unwrap());
    let shared = DistanceOptions {
        mlsd_w_t: 0.3,
        ..Default::default()
    };
    let want = a.distance(&b, Some(&shared)).unwrap();
    assert_ne!(want, a.distance(&b, None).unwrap());
    let kinds = KindDistanceOptions::default().with_mlsd(MlsdDistanceOptions {
        w_t: 0.3,
        ..Default::default()
    });
    assert_eq!(a.distance_with(&b, None, &kinds).unwrap(), want);
    let (d, flow) = a.match_with_kinds(&b, None, &kinds).unwrap();
    let (d0, flow0) = a.match_with(&b, Some(&shared)).unwrap();
    assert_eq!((d, flow.len()), (d0, flow0.len()));
    // The options' own raw next is never passed on.
    let stray = DistanceOptions {
        next: 16 as *const std::os::raw::c_void,
        ..shared
    };
    assert_eq!(a.distance(&b, Some(&stray)).unwrap(), want);

    let bad = KindDistanceOptions::default().with_mlsd(MlsdDistanceOptions {
        w_s: 2.0,
        ..Default::default()
    });
    let e = a.distance_with(&b, None, &bad).err().unwrap();
    assert_eq!(e.status, sys::TM_ERROR_INVALID_ARGUMENT);
    assert!(e.message.contains("tm_mlsd_distance_options"), "{}", e.message);
    assert!(e.message.contains("w_s"), "{}", e.message);

    let o = describe(topomatch::KIND_MRG);
    let (a, b) = (m1.describe(&o).unwrap(), m2.describe(&o).unwrap());
    let shared = DistanceOptions {
        mrg_weight: 0.2,
        ..Default::default()
    };
    let kinds = KindDistanceOptions::default().with_mrg(MrgDistanceOptions {
        weight: 0.2,
        ..Default::default()
    });
    assert_eq!(
        a.distance_with(&b, None, &kinds).unwrap(),
        a.distance(&b, Some(&shared)).unwrap()
    );

    let o = describe(topomatch::KIND_FUSED);
    let (a, b) = (m1.describe(&o).unwrap(), m2.describe(&o).unwrap());
    let shared = DistanceOptions {
        fused_strings_weight: 1.5,
        strings_alpha: 0.9,
        ..Default::default()
    };
    let kinds = KindDistanceOptions::default()
        .with_fused(FusedDistanceOptions {
            strings_weight: 1.5,
            ..Default::default()
        })
        .with_strings(StringsDistanceOptions {
            alpha: 0.9,
            ..Default::default()
        });
    let want = a.distance(&b, Some(&shared)).unwrap();
    assert_ne!(want, a.distance(&b, None).unwrap());
    assert_eq!(a.distance_with(&b, None, &kinds).unwrap(), want);
}

#[test]
fn an_index_takes_the_distance_links() {
    let ctx = Context::new().unwrap();
    let o = describe(topomatch::KIND_HEAT);
    let (a, b) = (hand(&ctx, 1).describe(&o).unwrap(), hand(&ctx, 7).describe(&o).unwrap());
    let kinds = KindDistanceOptions::default().with_heat(HeatDistanceOptions {
        spectrum_weight: 0.05,
        ..Default::default()
    });
    let index = ctx.index_with(&IndexOptions::default(), None, &kinds).unwrap();
    index.add(1, &b).unwrap();
    let (hits, _) = index.knn(&a, 1).unwrap();
    let shared = DistanceOptions {
        heat_spectrum_weight: 0.05,
        ..Default::default()
    };
    assert_eq!(hits[0].distance, a.distance(&b, Some(&shared)).unwrap());
    assert_ne!(hits[0].distance, a.distance(&b, None).unwrap());
    let bad = KindDistanceOptions::default().with_heat(HeatDistanceOptions {
        spectrum_weight: -1.0,
        ..Default::default()
    });
    let e = ctx.index_with(&IndexOptions::default(), None, &bad).err().unwrap();
    assert!(e.message.contains("spectrum_weight"), "{}", e.message);
}
