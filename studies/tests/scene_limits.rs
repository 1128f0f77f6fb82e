//! Scene values that make no sense for the layer are refused before anything runs.

mod common;

use common::indent;

/// An averaging length longer than the layer (1e9 m on the paper's 60 m layer, or 61 m) is exit
/// 2 with one line naming `failure.averaging_length` and its limit; the layer's own size (60 m)
/// is accepted by validation, and a fine zone larger than the layer is refused the same way
/// (`mesh.fine_zone`).
#[test]
fn values_larger_than_the_layer_are_refused() {
    for (arg, key) in [
        ("failure.averaging_length=1e9", "`failure.averaging_length`"),
        ("failure.averaging_length=61", "`failure.averaging_length`"),
        ("mesh.fine_zone=1e6", "`mesh.fine_zone`"),
    ] {
        let (code, _, err) = indent(&[
            "run",
            "--preset",
            "calibrated-b1.0",
            "--set",
            arg,
            "--end-time",
            "0.0001",
            "--quiet",
        ]);
        assert_eq!(code, 2, "{arg}: {err}");
        assert!(err.contains(key), "{arg}: {err}");
        assert!(
            err.contains("at most") || err.contains("<="),
            "{arg}: {err}"
        );
        assert_eq!(err.lines().count(), 1, "{arg}: {err}");
    }
    let scene = solver::Scene {
        failure: solver::FailureParams {
            averaging_length: 60.0,
            ..solver::Scene::paper(1.0).failure
        },
        ..solver::Scene::paper(1.0)
    };
    assert_eq!(scene.validate(), Ok(()));
}
