#pragma once
// numpy ⇄ Eigen for the extension modules: inputs are read in place when they
// are float64 and C-contiguous (py::array_t converts anything else once);
// outputs hand the Eigen result's own buffer to numpy, without a copy.

#include <string>
#include <utility>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <Eigen/Core>

#include "intent/common/error.hpp"

namespace intent::python {

namespace py = pybind11;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;
using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// "(3, 4)": the shape of `a`, for error messages.
inline std::string shape_text(const py::array& a) {
  std::string text = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) text += (i ? ", " : "") + std::to_string(a.shape(i));
  return text + (a.ndim() == 1 ? ",)" : ")");
}

inline std::string extent_text(Eigen::Index n) { return n >= 0 ? std::to_string(n) : "*"; }

/// A 1-D array of `n` values (n < 0: any length) as an Eigen view. Throws
/// intent::Error naming `what` otherwise.
inline Eigen::Map<const Eigen::VectorXd> vector_view(const Array& a, Eigen::Index n, const std::string& what) {
  if (a.ndim() != 1 || (n >= 0 && a.shape(0) != n))
    throw Error("", what, "expected an array of shape (" + extent_text(n) + ",), got " + shape_text(a));
  return {a.data(), a.shape(0)};
}

/// A 2-D array [rows × cols] (a negative extent: any) as a row-major Eigen view.
inline Eigen::Map<const RowMatrix> matrix_view(const Array& a, Eigen::Index rows, Eigen::Index cols,
                                               const std::string& what) {
  if (a.ndim() != 2 || (rows >= 0 && a.shape(0) != rows) || (cols >= 0 && a.shape(1) != cols))
    throw Error(
        "", what,
        "expected an array of shape (" + extent_text(rows) + ", " + extent_text(cols) + "), got " + shape_text(a));
  return {a.data(), a.shape(0), a.shape(1)};
}

/// Moves `m` into a numpy array of `shape` (its size must match), which then owns the buffer.
template <class M>
py::array_t<double> to_numpy(M&& m, std::vector<py::ssize_t> shape) {
  auto* owned = new std::decay_t<M>(std::forward<M>(m));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::decay_t<M>*>(p); });
  std::vector<py::ssize_t> strides(shape.size());
  py::ssize_t stride = sizeof(double);
  for (std::size_t i = shape.size(); i-- > 0;) strides[i] = stride, stride *= shape[i];
  return py::array_t<double>(shape, strides, owned->data(), free_when_done);
}

inline py::array_t<double> to_numpy(Eigen::VectorXd v) {
  const py::ssize_t n = v.size();
  return to_numpy(std::move(v), {n});
}

inline py::array_t<double> to_numpy(RowMatrix m) {
  const py::ssize_t r = m.rows(), c = m.cols();
  return to_numpy(std::move(m), {r, c});
}

}  // namespace intent::python
