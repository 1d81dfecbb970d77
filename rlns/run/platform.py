"""The platform a run was made on, and the portable mode (docs/reproducibility.md).

A seeded run is bit-identical on one machine, but its last bits depend on which machine
code the numerical libraries pick for the CPU at hand, and the chaotic dynamics of the
algorithms amplify a last-bit difference into other found counts. Measured on this
project's machine (runners/benchmarks/platform_bits.py), each of these changes bits:

- numpy's SIMD dispatch (``NPY_DISABLE_CPU_FEATURES``): float32 exp/sin and float64 tanh
  differ between X86_V3 (AVX2) and the X86_V2 baseline; on an AVX-512 machine (X86_V4)
  numpy also computes float64 exp/log (its own AVX512F kernels) and sin/cos/pow (SVML)
  with other kernels than the libm it calls below X86_V4;
- glibc's libm picks FMA variants of exp/log/sin/cos/pow by CPU (``GLIBC_TUNABLES``);
- OpenBLAS picks kernels by core type (``OPENBLAS_CORETYPE``: Haswell/Zen vs Nehalem
  change matmul and dot) and splits a dot product over its threads
  (``OPENBLAS_NUM_THREADS``);
- numba compiles for the host CPU (``NUMBA_CPU_NAME``): a fastmath reduction's vector
  width follows it.

:func:`platform_columns` records all of it in every row; :data:`PLATFORM_KEYS` are the parts
that decide bits (the ``platform`` digest), the CPU model is descriptive. The portable mode
(``runner.portable=true`` or ``RLNS_PORTABLE=1``) starts the process with :data:`PORTABLE_ENV`,
the x86-64-v2 level every x86-64 machine of the last 15 years has, so that runs of the same
package and glibc versions are bit-identical across such machines.

Importing this module imports nothing heavy: the pins must be set before numpy is imported.
"""

from __future__ import annotations

import ctypes
import functools
import hashlib
import json
import os
import platform
import re
import sys

PORTABLE_FLAG = "RLNS_PORTABLE"
# numpy 2.x's x86 dispatch targets above its X86_V2 baseline (a target numpy adds later is
# caught by check_portable, which requires that none is in use)
PORTABLE_ENV = {
    "NPY_DISABLE_CPU_FEATURES": "X86_V3 X86_V4 AVX512_ICL AVX512_SPR",
    "OPENBLAS_CORETYPE": "Nehalem",
    "OPENBLAS_NUM_THREADS": "1",
    "NUMBA_CPU_NAME": "generic",
    # glibc >= 2.33 names, then the older ones: libm's non-FMA exp/log/sin/cos/pow
    "GLIBC_TUNABLES": "glibc.cpu.hwcaps=-AVX2,-FMA,-AVX2_Usable,-FMA_Usable",
}
COLUMNS = [
    "platform", "platform_cpu", "platform_simd", "platform_blas", "platform_numba_cpu",
    "platform_versions", "platform_portable",
]
# what decides the bits of a seeded run; their digest is the ``platform`` column
PLATFORM_KEYS = ["platform_simd", "platform_blas", "platform_numba_cpu", "platform_versions", "platform_portable"]


def portable_requested(overrides: list[str]) -> bool:
    """True when ``RLNS_PORTABLE=1`` or the command line sets ``runner.portable=true``."""
    if os.environ.get(PORTABLE_FLAG, "") not in ("", "0"):
        return True
    pattern = re.compile(r"^\+{0,2}runner\.portable=(true|True|1|yes)$")
    return any(pattern.match(arg) for arg in overrides)


def portable_env_missing() -> dict[str, str]:
    """The pins of :data:`PORTABLE_ENV` this process was not started with."""
    return {k: v for k, v in PORTABLE_ENV.items() if os.environ.get(k) != v}


def exec_portable(argv: list[str]) -> None:
    """Restart this process (``python argv...``) with the portable pins set, unless they
    are set already; workers it spawns inherit them. Call before numpy is imported."""
    missing = portable_env_missing()
    if missing:
        env = {**os.environ, **missing, PORTABLE_FLAG: "1"}
        os.execve(sys.executable, [sys.executable, *argv], env)


def check_portable() -> None:
    """Raise RuntimeError when this process cannot make portable runs: a pin missing from
    its environment or not in effect (numpy imported before it was set)."""
    missing = portable_env_missing()
    info = platform_columns()
    core = f"core {PORTABLE_ENV['OPENBLAS_CORETYPE']} threads {PORTABLE_ENV['OPENBLAS_NUM_THREADS']}"
    blas = str(info["platform_blas"]).split("; ")
    if missing or info["platform_simd"] != "X86_V2" or not all(core in lib for lib in blas):
        raise RuntimeError(
            "runner.portable=true needs a process started with "
            + " ".join(f"{k}='{v}'" for k, v in PORTABLE_ENV.items())
            + f" (rlns-run restarts itself so; here: simd {info['platform_simd']}, blas {info['platform_blas']})"
        )


def _cpu_model() -> str:
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _simd() -> str:
    """numpy's baseline and the dispatch targets in use (``X86_V2+X86_V3``)."""
    from numpy._core import _multiarray_umath as umath

    found = [t for t in umath.__cpu_dispatch__ if umath.__cpu_features__.get(t)]
    return "+".join([*umath.__cpu_baseline__[-1:], *found])


def _openblas() -> list[str]:
    """``OpenBLAS <version> core <name> threads <n>`` of each OpenBLAS loaded (numpy's, scipy's)."""
    try:
        with open("/proc/self/maps") as fh:
            paths = sorted(set(re.findall(r"(/\S*openblas\S*\.so\S*)", fh.read())))
    except OSError:
        return []
    out = []
    for path in paths:
        lib = ctypes.CDLL(path)
        for suffix in ("64_", ""):
            for prefix in ("scipy_openblas", "openblas"):
                try:
                    config, core, threads = (getattr(lib, f"{prefix}_{n}{suffix}") for n in ("get_config", "get_corename", "get_num_threads"))
                except AttributeError:
                    continue
                config.restype = core.restype = ctypes.c_char_p
                version = config().decode().split()[1] if config() else "?"
                out.append(f"OpenBLAS {version} core {core().decode()} threads {threads()}")
                break
            else:
                continue
            break
    return out


@functools.cache
def platform_columns() -> dict[str, object]:
    """The row columns naming this process's platform (:data:`COLUMNS`), computed once."""
    import numpy
    import scipy.linalg  # noqa: F401  (loads scipy's OpenBLAS, which rotations and solvers use)

    versions = {"python": platform.python_version(), "glibc": platform.libc_ver()[1] or "none", "numpy": numpy.__version__}
    for name in ("scipy", "numba", "pyarrow"):
        try:
            versions[name] = __import__(name).__version__
        except ImportError:
            versions[name] = "none"
    try:
        import llvmlite.binding as llvm

        numba_cpu = os.environ.get("NUMBA_CPU_NAME") or llvm.get_host_cpu_name()
    except ImportError:
        numba_cpu = "none"
    columns = {
        "platform_cpu": f"{_cpu_model()} ({platform.machine()})",
        "platform_simd": _simd(),
        "platform_blas": "; ".join(_openblas()) or "unknown",
        "platform_numba_cpu": numba_cpu,
        "platform_versions": " ".join(f"{k} {v}" for k, v in versions.items()),
        "platform_portable": portable_env_missing() == {},
    }
    digest = hashlib.sha256(json.dumps([columns[k] for k in PLATFORM_KEYS]).encode()).hexdigest()[:10]
    return {"platform": digest, **columns}
