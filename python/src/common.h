// What every binding file of the Python package shares: arrays that own or view C++ memory
// without copying, progress callbacks that take the GIL, and the Bind* functions of each file.
#pragma once

#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "facies/core/error.h"
#include "facies/core/types.h"

namespace facies::python {

namespace py = pybind11;

// Strides of a C-order array of `T` with `shape`.
template <typename T>
std::vector<py::ssize_t> CStrides(const std::vector<py::ssize_t>& shape) {
  std::vector<py::ssize_t> strides(shape.size());
  py::ssize_t stride = sizeof(T);
  for (size_t i = shape.size(); i-- > 0;) {
    strides[i] = stride;
    stride *= shape[i];
  }
  return strides;
}

// A C-order array over a container's memory that takes the container over (moved into a
// capsule that the array holds): no copy. `Container` has data() of T*.
template <typename T, typename Container>
py::array_t<T> Own(Container&& container, std::vector<py::ssize_t> shape) {
  auto* heap = new std::decay_t<Container>(std::forward<Container>(container));
  py::capsule owner(heap, [](void* p) { delete static_cast<std::decay_t<Container>*>(p); });
  return py::array_t<T>(shape, CStrides<T>(shape), reinterpret_cast<T*>(heap->data()), owner);
}

// A C-order array over memory that `owner` (a Python object) keeps alive: no copy. Read-only
// unless `writeable`.
template <typename T>
py::array_t<T> View(const T* data, std::vector<py::ssize_t> shape, py::handle owner,
                    bool writeable) {
  py::array_t<T> array(shape, CStrides<T>(shape), data, owner);
  if (!writeable) {
    py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  }
  return array;
}

// An (n, 3) float32 array (any float dtype or nested list is converted) as #V by 3 positions.
Positions ToPositions(const py::handle& array, const char* what);
// An (n,) float array as floats; `what` names it in errors.
std::vector<float> ToFloats(const py::handle& array, const char* what);

// A Python callable as a C++ callback: it takes the GIL to run and re-raises its exception
// (which stops the job) when it throws; Ctrl-C also stops the job at the next call. An empty
// function for None. Copies share one reference, dropped with the GIL held.
template <typename... Args>
std::function<void(Args...)> Callback(const py::object& callable) {
  if (callable.is_none()) return {};
  std::shared_ptr<py::object> held(new py::object(callable), [](py::object* object) {
    py::gil_scoped_acquire gil;
    delete object;
  });
  return [held](Args... args) {
    py::gil_scoped_acquire gil;
    (*held)(args...);
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
  };
}

// The binding of each part of the library (one file each).
void BindCore(py::module_& m);
void BindModel(py::module_& m);
void BindRig(py::module_& m);
void BindAnim(py::module_& m);
void BindPhysics(py::module_& m);
void BindMocap(py::module_& m);
void BindSpeech(py::module_& m);
void BindRender(py::module_& m);
void BindCapture(py::module_& m);

}  // namespace facies::python
