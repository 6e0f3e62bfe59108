// intent._intent: the LibTorch-free core for Python — tabular MDPs, the
// soft-Bellman solver, the MaxEnt loss, its gradient and exact HVP, MaxEnt IRL
// (tabular, linear, mlp), worlds and planning, one binding file per area
// (core_bindings.hpp). Every long call releases the GIL.

#include "intent/common/error.hpp"
#include "intent/common/instruction_set.hpp"
#include "intent/common/version.hpp"
#include "python/src/core_bindings.hpp"

namespace intent::python {
namespace {

// `text` as a Python str, bytes that are not UTF-8 replaced (a path given as bytes): an error's text must
// never turn into a UnicodeDecodeError on its way to the caller.
py::str lenient(const std::string& text) {
  return py::reinterpret_steal<py::str>(
      PyUnicode_DecodeUTF8(text.data(), static_cast<Py_ssize_t>(text.size()), "replace"));
}

}  // namespace

// IntentError: every intent::Error, with its parts.
void bind_errors(py::module_& m) {
  // Bad input raises ValueError with the message the CLI prints after
  // "intent: error: " (the field a keyword, not a flag), and its parts.
  static py::exception<Error> error(m, "IntentError", PyExc_ValueError);
  error.doc() = R"doc(Bad input: a ValueError whose str() is the CLI's message; .file (empty for an
argument), .field (the keyword, or the field of the file; may be empty) and .message (what was found and
expected) are its parts.

Examples
--------
>>> import numpy as np
>>> try:
...     intent.MDP(np.zeros((2, 1, 2)), start=[1, 0], horizon=3)  # rows that sum to 0
... except intent.IntentError as e:
...     print(e.field)
transitions)doc";
  for (const char* part : {"file", "field", "message"}) error.attr(part) = "";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      py::object instance = py::handle(error.ptr())(lenient(e.what()));
      instance.attr("file") = lenient(e.file());
      instance.attr("field") = lenient(e.field());
      instance.attr("message") = lenient(e.message());
      PyErr_SetObject(error.ptr(), instance.ptr());
    }
  });
}

}  // namespace intent::python

PYBIND11_MODULE(_intent, m) {
  using namespace intent;
  using namespace intent::python;
  m.doc() = "intent's C++ core: tabular MDPs, the soft-Bellman solver, MaxEnt IRL, worlds and planning.";
  m.attr("__version__") = kVersion;
  m.attr("__march__") = INTENT_MARCH_NAME;
  m.attr("__isa__") = instruction_set();
  bind_errors(m);
  bind_mdps(m);
  bind_solver(m);
  bind_irl(m);
  bind_worlds(m);
  bind_planning(m);
  bind_scenes(m);
}
