// The compiled part of the `synil` Python package (python/synil/__init__.py re-exports it):
// the C++ library's scorer, readers, doctor and reward model on NumPy arrays (docs/python.md).
#include <pybind11/pybind11.h>

#include <stdexcept>

#include "bindings.h"
#include "synil/core/errors.h"
#include "synil/core/version.h"

PYBIND11_MODULE(_synil, m) {
  namespace py = pybind11;
  m.doc() = "synil's C++ library from Python (docs/python.md)";
  m.attr("__version__") = synil::kSynilVersion;
  m.attr("git_hash") = synil::kSynilGitHash;
  // InputError is a ValueError: the input is wrong, and the message names the file, episode,
  // step or field as the tools' messages do.
  static py::exception<synil::InputError> inputError(m, "InputError", PyExc_ValueError);
  // The library's argument checks (std::invalid_argument) are input errors to a Python caller.
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const synil::InputError& e) {
      inputError(e.what());
    } catch (const std::invalid_argument& e) {
      inputError(e.what());
    }
  });
  synil::python::bindScoring(m);
  synil::python::bindData(m);
  synil::python::bindModels(m);
  synil::python::bindPeerScorers(m);
}
