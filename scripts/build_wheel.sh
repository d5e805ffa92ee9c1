#!/usr/bin/env bash
# Builds bvkit's binary wheel for one Python and repairs it into dist/.
#
#   scripts/build_wheel.sh PYTHON [TOOLS_PYTHON]
#
# PYTHON builds the wheel: scikit-build-core, nanobind and numpy come from it when it
# has them (the repository's .venv), else from a build venv made once under
# build/wheel-env/ (no build isolation: CMake's tree in build/{wheel_tag} and
# ccache make a rebuild incremental). TOOLS_PYTHON (default .venv/bin/python)
# runs auditwheel, which copies libtbb and libhwy into the wheel (bvkit.libs/),
# points the extension's RPATH at them and gives it the manylinux tag its
# symbols allow. Prints `auditwheel show` and the wheel's size.
set -euo pipefail

python=${1:?usage: scripts/build_wheel.sh PYTHON [TOOLS_PYTHON]}
tools=${2:-.venv/bin/python}
tools_bin=$(cd "$(dirname "$tools")" && pwd)  # absolute: auditwheel runs patchelf from a temp dir
raw=build/wheelhouse
mkdir -p "$raw" dist

version=$("$python" -c 'import sys; print("%d.%d" % sys.version_info[:2])')
# The repository's venv for its own version: the same build tree (build/{wheel_tag}) as make install.
if [ -x .venv/bin/python ] && [ "$(.venv/bin/python -c 'import sys; print("%d.%d" % sys.version_info[:2])')" = "$version" ]; then
  python=.venv/bin/python
fi
# numpy's headers too: the bindings make their small result arrays with its C API.
build_tools='import scikit_build_core, nanobind, numpy'
if ! "$python" -c "$build_tools" 2>/dev/null; then
  env_dir=build/wheel-env/py$version
  [ -x "$env_dir/bin/python" ] || "$python" -m venv "$env_dir"
  "$env_dir/bin/python" -c "$build_tools" 2>/dev/null \
    || "$env_dir/bin/python" -m pip install -q --upgrade pip scikit-build-core nanobind 'numpy>=2.0'
  python=$env_dir/bin/python
fi
"$tools" -c 'import auditwheel' 2>/dev/null || "$tools" -m pip install -q auditwheel patchelf

echo "== wheel for Python $version ($python)"
export CMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER:-ccache}
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$(cd .. && pwd)}
export CMAKE_BUILD_PARALLEL_LEVEL=${CMAKE_BUILD_PARALLEL_LEVEL:-$(nproc)}
before=$(ls "$raw")
"$python" -m pip wheel -q --no-build-isolation --no-deps -w "$raw" .
# The wheel pip just wrote (the newest one for this version's tag).
tag=$("$python" -c 'import sys; v = sys.version_info; print("cp312-abi3" if v >= (3, 12) else "cp%d%d-cp%d%d" % (v[0], v[1], v[0], v[1]))')
wheel=$(ls -t "$raw"/bvkit-*-"$tag"-*.whl | head -1)
[ -n "$wheel" ] || { echo "no $tag wheel in $raw (had: $before)"; exit 1; }

# auditwheel needs patchelf on PATH: the PyPI package puts it beside TOOLS_PYTHON.
PATH=$tools_bin:$PATH "$tools" -m auditwheel repair -w dist "$wheel" >build/wheelhouse/repair.log 2>&1 \
  || { cat build/wheelhouse/repair.log; exit 1; }
grep -v '^INFO:' build/wheelhouse/repair.log || true
repaired=$(ls -t dist/bvkit-*-"$tag"-*manylinux*.whl | head -1)
PATH=$tools_bin:$PATH "$tools" -m auditwheel show "$repaired"
echo "size: $(du -k "$repaired" | cut -f1) KiB  $repaired"
