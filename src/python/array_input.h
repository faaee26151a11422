// NumPy arrays into the C++ library: a float64 C-contiguous view of the caller's array when it
// already is one (no copy), a converted copy for float32 or a strided layout, and an InputError
// naming the argument for anything else (integer or object dtypes, wrong rank, NaN/Inf).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>

namespace synil::python {

namespace py = pybind11;
using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

// `what` names the argument in messages, as "synil.score: data". minRank <= ndim <= maxRank.
// copied (if non-null) says whether the data had to be converted.
DoubleArray asDoubleArray(const py::handle& object, const std::string& what, int minRank,
                          int maxRank, bool* copied = nullptr);

// Throws InputError naming the first non-finite value of row-major (rows x cols) data as
// "<what>: non-finite value nan at step t, column c" (rowsPerWindow > 0: "window w, step t").
void requireFinite(const double* data, long rows, long cols, const std::string& what,
                   long rowsPerWindow = 0);

// A new float64 NumPy array of `size` values copied from `data`.
py::array_t<double> vectorArray(const double* data, long size);
// A new C-contiguous float64 (rows x cols) NumPy array copied from row-major `data`.
py::array_t<double> matrixArray(const double* data, long rows, long cols);

}  // namespace synil::python
