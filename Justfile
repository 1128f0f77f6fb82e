# Thin wrapper over cargo: every recipe is one line you could type yourself.

# Run a built-in study, e.g. `just study size-effect`
study NAME *ARGS:
    cargo study {{NAME}} {{ARGS}}

# The test command of the README (what CI runs)
test:
    cargo test --workspace

# Element-steps per second of the solver
bench:
    cargo bench -p indent-solver --bench element_steps

# Review snapshot changes
snap:
    cargo insta review

fmt:
    cargo fmt --all

lint:
    cargo clippy --workspace --all-targets -- -D warnings
