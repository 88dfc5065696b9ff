# Mirrors .ci/run. `pip install rust-just` gives the `just` binary.

# Format the workspace.
fmt:
    cargo fmt --all

# Lint as CI does.
lint:
    cargo fmt --all --check
    cargo clippy --workspace --all-targets --locked -- -D warnings

# The test suite, as CI runs it.
test:
    cargo test --workspace --locked

# Benchmarks: one converged case per model, then sweep throughput.
bench:
    cargo bench -p bearing-dynamics --bench simulate

# Simulate one case file, e.g. `just simulate sweeps/cases/cwru-6205-outer.toml`.
simulate CASE:
    cargo run --release --locked -p bearing-cli -- simulate {{CASE}}

# Everything CI checks.
ci:
    bash .ci/run
