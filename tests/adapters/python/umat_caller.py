"""libgapstiff_umat called from Python through its C ABI (gapstiff_umat.h) exactly as Abaqus/
Standard calls a UMAT, one material point at a time (the Python twin of
examples/adapters/abaqus/umat_caller.hpp's MaterialPoint): the caller owns the committed state
(STRESS, STRAN, STATEV), every call starts from it with the whole increment DSTRAN, DDSDDE comes
back column-major, and PNEWDT < 1 means the increment is refused."""

import ctypes

import numpy as np

_double_p = ctypes.POINTER(ctypes.c_double)
_int_p = ctypes.POINTER(ctypes.c_int)


def load(path):
    """The library's umat_ with its argument types."""
    lib = ctypes.CDLL(str(path))
    f = lib.umat_
    f.restype = None
    d, i = _double_p, _int_p
    f.argtypes = ([d] * 18 + [ctypes.c_char_p] + [i] * 4 + [d, i, d, d, d, d, d, d] + [i] * 6 +
                  [ctypes.c_size_t])
    return f


def _doubles(values):
    a = (ctypes.c_double * max(1, len(values)))()
    for k, v in enumerate(values):
        a[k] = v
    return a


class UmatPoint:
    """One material point with NTENS = len(stress) (6, or 4 for plane strain)."""

    def __init__(self, umat, props, stress, nstatv=5):
        self.umat = umat
        self.props = list(props)
        self.stress = np.array(stress, dtype=float)
        self.ntens = len(self.stress)
        self.strain = np.zeros(self.ntens)
        self.statev = np.zeros(nstatv)
        self.kinc = 1

    def trial(self, dstran):
        """Calls umat_ from the committed state with `dstran`; returns (stress, ddsdde, statev,
        pnewdt) without committing."""
        n = self.ntens
        stress = _doubles(self.stress)
        statev = _doubles(self.statev)
        ddsdde = _doubles([0.0] * n * n)
        sse, spd, scd, rpl, drpldt = (ctypes.c_double(0.0) for _ in range(5))
        ddsddt, drplde = _doubles([0.0] * n), _doubles([0.0] * n)
        stran, dstran_ = _doubles(self.strain), _doubles(dstran)
        time, dtime = _doubles([0.0, 0.0]), ctypes.c_double(1.0)
        temp, dtemp = ctypes.c_double(293.0), ctypes.c_double(0.0)
        predef, dpred = _doubles([0.0]), _doubles([0.0])
        cmname = ctypes.create_string_buffer(b"GAPSTIFF", 80)
        ndi, nshr, ntens = ctypes.c_int(3), ctypes.c_int(n - 3), ctypes.c_int(n)
        nstatv, nprops = ctypes.c_int(len(self.statev)), ctypes.c_int(len(self.props))
        props = _doubles(self.props)
        coords, drot = _doubles([0.0] * 3), _doubles([1, 0, 0, 0, 1, 0, 0, 0, 1])
        pnewdt, celent = ctypes.c_double(1e36), ctypes.c_double(1.0)
        dfgrd = _doubles([1, 0, 0, 0, 1, 0, 0, 0, 1])
        noel, npt, layer, kspt = (ctypes.c_int(1) for _ in range(4))
        jstep, kinc = (ctypes.c_int * 4)(1, 1, 0, 0), ctypes.c_int(self.kinc)
        r = ctypes.byref
        self.umat(stress, statev, ddsdde, r(sse), r(spd), r(scd), r(rpl), ddsddt, drplde,
                  r(drpldt), stran, dstran_, time, r(dtime), r(temp), r(dtemp), predef, dpred,
                  cmname, r(ndi), r(nshr), r(ntens), r(nstatv), props, r(nprops), coords, drot,
                  r(pnewdt), r(celent), dfgrd, dfgrd, r(noel), r(npt), r(layer), r(kspt), jstep,
                  r(kinc), 80)
        D = np.array(ddsdde[:n * n]).reshape(n, n).T  # column-major
        return np.array(stress[:n]), D, np.array(statev[:len(self.statev)]), pnewdt.value

    def increment(self, dstran):
        """One committed increment; returns (stress, ddsdde, statev), or None when refused."""
        stress, D, statev, pnewdt = self.trial(dstran)
        if pnewdt < 1.0:
            return None
        self.stress, self.statev = stress, statev
        self.strain = self.strain + np.asarray(dstran, dtype=float)
        self.kinc += 1
        return stress, D, statev
