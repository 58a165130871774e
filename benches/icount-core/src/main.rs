//! Instruction-count harness of the core alone, in either precision: `bipedyn-icount-core OP N` runs OP N times
//! on biped11; callgrind totals of N and 0 runs give the instructions per call (benches/icount/run.sh with
//! `B=` this binary). Built twice, without and with the feature `f32` (`benches/icount-core/run.sh`).
//! OPs: fk, rnea, crba, aba, sincos (the vectorised kernel on the 11 joint angles), sincos_libm (the `libm`
//! crate's `sincos`/`sincosf` on the same angles, one at a time).
use bipedyn_core::math::{sin_cos, sin_cos_slice, Real};
use bipedyn_core::model::biped11;
use bipedyn_core::{aba, crba, forward_kinematics, rnea, Data};
use std::hint::black_box;

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let op = a[1].as_str();
    let n: usize = a[2].parse().unwrap();
    let model = biped11::biped11();
    let mut data = Data::new(&model);
    let q: Vec<Real> = (0..model.nq())
        .map(|i| 0.05 * (i as Real + 1.0).sin())
        .collect();
    let v: Vec<Real> = (0..model.nv())
        .map(|i| 0.3 * (i as Real + 2.0).cos())
        .collect();
    let tau: Vec<Real> = rnea(&model, &mut data, &q, &v, &v)
        .unwrap()
        .iter()
        .copied()
        .collect();
    let (mut s, mut c) = (vec![0.0; q.len()], vec![0.0; q.len()]);
    match op {
        "fk" => {
            for _ in 0..n {
                forward_kinematics(&model, &mut data, black_box(&q)).unwrap();
            }
        }
        "rnea" => {
            for _ in 0..n {
                rnea(&model, &mut data, black_box(&q), &v, &v).unwrap();
            }
        }
        "crba" => {
            for _ in 0..n {
                crba(&model, &mut data, black_box(&q)).unwrap();
            }
        }
        "aba" => {
            for _ in 0..n {
                aba(&model, &mut data, black_box(&q), &v, &tau).unwrap();
            }
        }
        "sincos" => {
            for _ in 0..n {
                sin_cos_slice(black_box(&q), &mut s, &mut c);
                black_box((&s, &c));
            }
        }
        "sincos_libm" => {
            for _ in 0..n {
                for ((x, si), ci) in black_box(&q).iter().zip(&mut s).zip(&mut c) {
                    (*si, *ci) = sin_cos(*x);
                }
                black_box((&s, &c));
            }
        }
        other => {
            eprintln!("unknown op {other:?}");
            std::process::exit(2);
        }
    }
}
