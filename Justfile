# Thin wrapper over cargo: every recipe is one line you could type yourself.

# Run a built-in study, e.g. `just study size-effect`
study NAME *ARGS:
    cargo study {{NAME}} {{ARGS}}

# Regenerate the committed reports of every built-in study (cached cases are reused)
reports:
    for s in smoke size-effect fragmentation calibration calibration-fraction length-scale mesh-convergence mesh-peak fluidity size-strength speed-accuracy stability stability-contact domain limit-load; do cargo study $s --quiet || exit 1; done

# The test command of the README (what CI runs)
test:
    cargo test --workspace

# The smoke study as a Slurm job array on a throwaway single-node Slurm (installs slurm-wlm and munge as root; skips otherwise)
cluster-test:
    .ci/cluster-test

# Element-steps per second of the solver
bench:
    cargo bench -p indent-solver --bench element_steps

# Review snapshot changes (needs cargo-insta: `cargo install cargo-insta --locked`)
snap:
    cargo insta review

fmt:
    cargo fmt --all

lint:
    cargo clippy --workspace --all-targets -- -D warnings
