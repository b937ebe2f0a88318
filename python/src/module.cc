// The extension module facies._facies: the library's facade for Python, data as NumPy arrays
// (docs/python.md). The package facies (python/facies/__init__.py) re-exports it.
#include "common.h"

PYBIND11_MODULE(_facies, m) {
  namespace py = pybind11;
  using namespace facies::python;
  m.doc() = "facies: a facial animation engine (the C++ library's facade, data as NumPy arrays).";
  // Bad input: facies::Error, whose message says where and what was expected.
  py::register_exception<facies::Error>(m, "Error", PyExc_ValueError);
  m.attr("__version__") = FACIES_VERSION;
  m.attr("with_speech") = static_cast<bool>(FACIES_WITH_SPEECH);
  m.attr("with_render") = static_cast<bool>(FACIES_WITH_RENDER);
  m.attr("with_capture") = static_cast<bool>(FACIES_WITH_CAPTURE);
  BindCore(m);
  BindModel(m);
  BindRig(m);
  BindAnim(m);
  BindPhysics(m);
  BindMocap(m);
#if FACIES_WITH_SPEECH
  BindSpeech(m);
#endif
#if FACIES_WITH_RENDER
  BindRender(m);
#endif
#if FACIES_WITH_CAPTURE
  BindCapture(m);
#endif
}
