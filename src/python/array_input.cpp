#include "array_input.h"

#include <cmath>
#include <cstring>
#include <string>

#include "synil/core/errors.h"

namespace synil::python {

namespace {

std::string shapeText(const py::array& array) {
  std::string text = "(";
  for (py::ssize_t d = 0; d < array.ndim(); ++d)
    text += (d ? ", " : "") + std::to_string(array.shape(d));
  return text + (array.ndim() == 1 ? ",)" : ")");
}

}  // namespace

DoubleArray asDoubleArray(const py::handle& object, const std::string& what, int minRank,
                          int maxRank, bool* copied) {
  if (!py::isinstance<py::array>(object))
    throw InputError(what + ": expected a NumPy array, got " +
                     py::str(object.get_type().attr("__name__")).cast<std::string>());
  const py::array array = py::reinterpret_borrow<py::array>(object);
  const py::dtype dtype = array.dtype();
  const char kind = dtype.kind();
  // Only floating input is taken: an integer array of states is more likely a mistake (labels,
  // indices) than data, and converting it silently would hide that.
  const bool isDouble = dtype.is(py::dtype::of<double>());
  const bool isFloat = dtype.is(py::dtype::of<float>());
  if (!isDouble && !isFloat)
    throw InputError(what + ": dtype " + py::str(py::handle(dtype)).cast<std::string>() +
                     " (kind '" + std::string(1, kind) +
                     "') is not accepted: pass float64 (used as is) or " + "float32 (converted)");
  if (array.ndim() < minRank || array.ndim() > maxRank)
    throw InputError(what + ": shape " + shapeText(array) + " has " + std::to_string(array.ndim()) +
                     " dimensions, expected " +
                     (minRank == maxRank
                          ? std::to_string(minRank)
                          : std::to_string(minRank) + " to " + std::to_string(maxRank)));
  const bool contiguous = (array.flags() & py::array::c_style) != 0;
  if (copied) *copied = !(isDouble && contiguous);
  if (isDouble && contiguous) return py::reinterpret_borrow<DoubleArray>(array);
  return DoubleArray::ensure(array);  // a C-contiguous float64 copy
}

void requireFinite(const double* data, long rows, long cols, const std::string& what,
                   long rowsPerWindow) {
  for (long r = 0; r < rows; ++r)
    for (long c = 0; c < cols; ++c) {
      if (std::isfinite(data[r * cols + c])) continue;
      const std::string at = rowsPerWindow > 0 ? "window " + std::to_string(r / rowsPerWindow) +
                                                     ", step " + std::to_string(r % rowsPerWindow)
                                               : "step " + std::to_string(r);
      throw InputError(what + ": non-finite value " + std::to_string(data[r * cols + c]) + " at " +
                       at + ", column " + std::to_string(c));
    }
}

py::array_t<double> vectorArray(const double* data, long size) {
  py::array_t<double> out(size);
  if (size > 0) std::memcpy(out.mutable_data(), data, sizeof(double) * size);
  return out;
}

py::array_t<double> matrixArray(const double* data, long rows, long cols) {
  py::array_t<double> out({rows, cols});
  if (rows * cols > 0) std::memcpy(out.mutable_data(), data, sizeof(double) * rows * cols);
  return out;
}

}  // namespace synil::python
