//! The metric index through the safe wrapper: exact results against a brute-force scan.
use std::sync::Arc;
use std::thread;

use topomatch::{sys, Context, CreatureOptions, DescribeOptions, IndexOptions, MeshOptions, Signature};

fn describe(ctx: &Context, kind: i32, seed: u64) -> Signature {
    let c = CreatureOptions {
        creature: kind,
        seed,
        resolution: 40.0,
        ..Default::default()
    };
    ctx.creature(&c, &MeshOptions::default())
        .unwrap()
        .describe(&DescribeOptions::default())
        .unwrap()
}

fn library(ctx: &Context) -> Vec<(u64, Signature)> {
    let mut out = Vec::new();
    for kind in 0..6 {
        for pose in 0..2u64 {
            out.push((100 * kind as u64 + pose, describe(ctx, kind, 1 + pose)));
        }
    }
    out
}

fn brute_force(lib: &[(u64, Signature)], query: &Signature) -> Vec<(f64, u64)> {
    let mut v: Vec<(f64, u64)> = lib
        .iter()
        .map(|(id, s)| (query.distance(s, None).unwrap(), *id))
        .collect();
    v.sort_by(|a, b| a.partial_cmp(b).unwrap());
    v
}

#[test]
fn knn_range_and_edits_match_a_brute_force_scan() {
    let ctx = Context::new().unwrap();
    let lib = library(&ctx);
    let query = describe(&ctx, sys::TM_CREATURE_BIPED, 9);
    let index = ctx.index(&IndexOptions::default()).unwrap();
    for (id, s) in &lib {
        index.add(*id, s).unwrap();
        index.set_label(*id, &format!("asset-{}", id)).unwrap();
    }
    assert_eq!(index.len().unwrap(), lib.len());
    let want = brute_force(&lib, &query);
    let (hits, stats) = index.knn(&query, 5).unwrap();
    let got: Vec<(f64, u64)> = hits.iter().map(|h| (h.distance, h.id)).collect();
    assert_eq!(got, want[..5].to_vec()); // bit-identical distances, ties by id
    assert!(hits[0].id == 0 || hits[0].id == 1, "a biped is nearest: {:?}", got);
    assert_eq!(stats.entries, lib.len() as u64);
    assert!(stats.exact_evaluations >= 1 && stats.exact_evaluations <= lib.len() as u64);
    let radius = (want[2].0 + want[3].0) / 2.0;
    let (within, _) = index.range(&query, radius).unwrap();
    assert_eq!(
        within.iter().map(|h| (h.distance, h.id)).collect::<Vec<_>>(),
        want[..3].to_vec()
    );
    assert_eq!(index.label(301).unwrap(), "asset-301");
    assert!(index.contains(301).unwrap() && !index.contains(7).unwrap());
    let mut ids: Vec<u64> = lib.iter().map(|(id, _)| *id).collect();
    ids.sort();
    assert_eq!(index.ids().unwrap(), ids);

    index.remove(hits[0].id).unwrap();
    assert_eq!(
        index.remove(hits[0].id).err().unwrap().status,
        sys::TM_ERROR_OUT_OF_RANGE
    );
    assert_eq!(
        index.add(301, &lib[0].1).err().unwrap().status,
        sys::TM_ERROR_INVALID_ARGUMENT
    );
    index.rebuild().unwrap();
    let (after, _) = index.knn(&query, 100).unwrap();
    let rest: Vec<(f64, u64)> = want.iter().copied().filter(|&(_, id)| id != hits[0].id).collect();
    assert_eq!(after.iter().map(|h| (h.distance, h.id)).collect::<Vec<_>>(), rest);

    let bytes = index.serialize().unwrap();
    let back = ctx.index_from_bytes(&bytes).unwrap();
    let pairs = |v: Vec<topomatch::Hit>| v.iter().map(|h| (h.distance, h.id)).collect::<Vec<_>>();
    assert_eq!(
        pairs(back.knn(&query, 4).unwrap().0),
        pairs(index.knn(&query, 4).unwrap().0)
    );
    assert_eq!(back.label(301).unwrap(), "asset-301");
    let mut bad = bytes.clone();
    let mid = bad.len() / 2;
    bad[mid] ^= 1;
    let status = ctx.index_from_bytes(&bad).err().unwrap().status;
    assert!(
        status == sys::TM_ERROR_CORRUPT_DATA || status == sys::TM_ERROR_TRUNCATED,
        "{}",
        status
    );
}

#[test]
fn batch_build_and_queries_from_threads_while_a_writer_adds() {
    let ctx = Context::new().unwrap();
    let lib = library(&ctx);
    let query = Arc::new(describe(&ctx, sys::TM_CREATURE_HAND, 4));
    let index = Arc::new(
        ctx.index(&IndexOptions {
            num_threads: 2,
            ..Default::default()
        })
        .unwrap(),
    );
    let (ids, sigs): (Vec<u64>, Vec<&Signature>) = lib[..8].iter().map(|(id, s)| (*id, s)).unzip();
    index.add_batch(&ids, &sigs).unwrap();
    assert_eq!(
        index.add_batch(&ids[..2], &sigs[..1]).err().unwrap().status,
        sys::TM_ERROR_INVALID_ARGUMENT
    );
    let want = index.knn(&query, 3).unwrap().0;
    let readers: Vec<_> = (0..3)
        .map(|_| {
            let (index, query) = (index.clone(), query.clone());
            thread::spawn(move || {
                for _ in 0..10 {
                    let (hits, _) = index.knn(&query, 3).unwrap();
                    assert_eq!(hits.len(), 3);
                }
            })
        })
        .collect();
    for (id, s) in &lib[8..] {
        index.add(*id, s).unwrap(); // waits for the readers' lock, never corrupts them
    }
    for r in readers {
        r.join().unwrap();
    }
    assert_eq!(index.len().unwrap(), lib.len());
    let all = brute_force(&lib, &query);
    assert_eq!(
        index
            .knn(&query, 3)
            .unwrap()
            .0
            .iter()
            .map(|h| (h.distance, h.id))
            .collect::<Vec<_>>(),
        all[..3].to_vec()
    );
    // the first 8 were a subset, so the new nearest are at least as near
    assert!(all[0].0 <= want[0].distance);
}
