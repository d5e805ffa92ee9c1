#!/usr/bin/env bash
# Tests a built wheel as a user gets it:
#
#   scripts/test_wheel.sh WHEEL PYTHON
#
# A fresh venv (build/wheel-test/pyX.Y) gets numpy, pytest and hypothesis from
# PyPI and the wheel, nothing else. Then, in a private mount namespace
# (unshare -m, as root) where an empty file is bind-mounted over every system
# libtbb and libhwy (so a load of them fails), it prints ldd of the installed
# extension (it must resolve libtbb and libhwy inside bvkit.libs/), runs the
# public-API smoke test (scripts/wheel_smoke.py) and the fast part of
# tests/python, copied out of the source tree so that `import bvkit` is the
# installed package.
set -euo pipefail

wheel=${1:?usage: scripts/test_wheel.sh WHEEL PYTHON}
python=${2:?usage: scripts/test_wheel.sh WHEEL PYTHON}
root=$(pwd)
version=$("$python" -c 'import sys; print("%d.%d" % sys.version_info[:2])')
venv=$root/build/wheel-test/py$version
work=$root/build/wheel-test/tests-py$version

# The fast, self-contained part of the suite (about a minute on 2 cores): no
# trimesh, CLI or Dask, which the fresh venv does not have.
FAST_TESTS="test_aabb.py test_kdop.py test_sphere.py test_obb.py test_batch.py test_input.py
            test_errors.py test_nan_policy.py test_interop.py"

echo "== test-wheel: $(basename "$wheel") on Python $version"
"$python" -m venv --clear "$venv"
"$venv/bin/python" -m pip install -q --upgrade pip
# hypothesis pinned as in the Makefile; that release needs Python >= 3.11, so
# 3.10 gets the newest one that installs (the fast files draw few examples).
"$venv/bin/python" -m pip install -q numpy pytest "hypothesis==6.170.40" "$wheel" 2>/dev/null \
  || "$venv/bin/python" -m pip install -q numpy pytest hypothesis "$wheel"
"$venv/bin/python" -m pip list --format=freeze | tr '\n' ' '; echo

rm -rf "$work"; mkdir -p "$work"
for f in conftest.py bv_checks.py strategies.py $FAST_TESTS; do cp "tests/python/$f" "$work/"; done
cp scripts/wheel_smoke.py "$work/"

# Inside the namespace: hide the system copies, then test.
inner=$(cat <<'EOF'
set -euo pipefail
hidden=0
for lib in /usr/lib/x86_64-linux-gnu/libtbb*.so* /usr/lib/x86_64-linux-gnu/libhwy*.so* \
           /usr/lib/aarch64-linux-gnu/libtbb*.so* /usr/lib/aarch64-linux-gnu/libhwy*.so*; do
  [ -e "$lib" ] || continue
  mount --bind /tmp/bvkit-empty-lib "$lib"; hidden=$((hidden + 1))
done
echo "hidden: $hidden system libtbb/libhwy files (each now an empty file)"
if [ "$hidden" -gt 0 ] && "$VENV/bin/python" -c 'import ctypes; ctypes.CDLL("libtbb.so.12")' 2>/dev/null; then
  echo "FAIL: the system libtbb still loads"; exit 1
fi
cd "$WORK"
ext=$("$VENV/bin/python" -c 'import importlib.util as u; print(u.find_spec("bvkit._core").origin)')
echo "extension: $ext"
ldd "$ext" | grep -E 'tbb|hwy|not found' | sed 's/^/  ldd: /'
if ldd "$ext" | grep -E 'tbb|hwy' | grep -v '/bvkit.libs/'; then
  echo "FAIL: libtbb/libhwy resolved outside the wheel"; exit 1
fi
if ldd "$ext" | grep -q 'not found'; then echo "FAIL: a library is not found"; exit 1; fi
"$VENV/bin/python" wheel_smoke.py
start=$(date +%s)
"$VENV/bin/python" -m pytest -q -p no:cacheprovider $FAST_TESTS
echo "fast suite: $(( $(date +%s) - start )) s on Python $PYVERSION"
EOF
)
: >/tmp/bvkit-empty-lib
if [ "$(id -u)" = 0 ] && unshare -m true 2>/dev/null; then
  WORK=$work VENV=$venv PYVERSION=$version FAST_TESTS=$FAST_TESTS unshare -m bash -c "$inner"
else
  echo "test-wheel: not root (or no unshare): the system libtbb/libhwy stay visible"
  WORK=$work VENV=$venv PYVERSION=$version FAST_TESTS=$FAST_TESTS bash -c "${inner//mount --bind/true}"
fi
