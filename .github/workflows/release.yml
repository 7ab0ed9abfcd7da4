# Release builds: the abi3 wheels (Python >= 3.9; each carries the `deasim` command)
# and the CLI as standalone archives, for Linux (manylinux 2014, x86_64 and aarch64)
# and macOS (x86_64 and arm64). Runs on a pushed tag v*; it does not run on the
# development machine, where scripts/build-wheel builds and scripts/test-wheel
# tests the wheel of that platform. Windows is not built: the result folders' safe
# writes use Unix file APIs (O_NOFOLLOW, inode identity, permission modes).
name: release
on:
  push:
    tags: ["v*"]
  workflow_dispatch:

jobs:
  wheels:
    strategy:
      matrix:
        include:
          - { os: ubuntu-latest, target: x86_64-unknown-linux-gnu, manylinux: "2014" }
          - { os: ubuntu-latest, target: aarch64-unknown-linux-gnu, manylinux: "2014" }
          - { os: macos-13, target: x86_64-apple-darwin }
          - { os: macos-14, target: aarch64-apple-darwin }
    runs-on: ${{ matrix.os }}
    steps:
      - uses: actions/checkout@v4
      - uses: PyO3/maturin-action@v1
        with:
          working-directory: crates/deasim-py
          target: ${{ matrix.target }}
          manylinux: ${{ matrix.manylinux || 'auto' }}
          args: --release --locked --out ../../dist
      - uses: actions/upload-artifact@v4
        with:
          name: wheel-${{ matrix.target }}
          path: dist/*.whl

  cli:
    strategy:
      matrix:
        include:
          - { os: ubuntu-latest, target: x86_64-unknown-linux-gnu }
          - { os: ubuntu-24.04-arm, target: aarch64-unknown-linux-gnu }
          - { os: macos-13, target: x86_64-apple-darwin }
          - { os: macos-14, target: aarch64-apple-darwin }
    runs-on: ${{ matrix.os }}
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
      - run: cargo build --release --locked -p deasim-cli
      - name: archive
        run: |
          name=deasim-${GITHUB_REF_NAME}-${{ matrix.target }}
          mkdir "$name" && cp target/release/deasim README.md CHANGELOG.md "$name"/
          tar czf "$name.tar.gz" "$name"
      - uses: actions/upload-artifact@v4
        with:
          name: cli-${{ matrix.target }}
          path: "*.tar.gz"

  test-wheel:
    needs: wheels
    runs-on: ubuntu-latest
    steps:
      - uses: actions/checkout@v4
      - uses: dtolnay/rust-toolchain@stable
      - uses: actions/download-artifact@v4
        with:
          name: wheel-x86_64-unknown-linux-gnu
          path: dist
      - run: cargo build --release --locked -p deasim-cli
      - run: bash scripts/test-wheel dist/*.whl target/release/deasim
