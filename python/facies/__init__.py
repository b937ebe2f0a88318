"""facies for Python: the facial animation engine's library, data as NumPy arrays.

    import facies
    rig = facies.Rig()                                  # the built-in head, default rig
    vertices = rig.deform({"jaw_open": 0.4})            # (V, 3) float32, centimetres
    said = facies.speak("Hello there.")                 # audio, phonemes, visemes, timeline

Every capability is the C++ library's facade (include/facies/*); errors are facies.Error
(a ValueError) with the library's message; long calls release the GIL and take progress
callbacks. docs/python.md has the tour.
"""

from ._facies import *  # noqa: F401,F403
from ._facies import Error, Rig, __version__  # noqa: F401
from . import _facies

_default_rig = None


def default_rig():
    """The default rig on the built-in head, built once per process and shared."""
    global _default_rig
    if _default_rig is None:
        _default_rig = Rig()
    return _default_rig


if _facies.with_speech:

    def speak(text=None, rig=None, voice="en-us", recording=None, sample_rate=None, **options):
        """Speech as one call: text (espeak-ng), a recording with its transcript, or a
        recording alone (speech recognition) -> a Speech with .audio, .samples (N,) float32,
        .sample_rate (Hz), .phonemes, .visemes and .timeline of the rig's parameters.

        rig: default_rig() unless given. recording: an Audio, an (N,) float array with
        sample_rate, or a sound file's path. Other options: see facies.speak_with.
        """
        if rig is None:
            rig = default_rig()
        if isinstance(recording, str) or hasattr(recording, "__fspath__"):
            recording = read_audio(recording)  # noqa: F405
        elif recording is not None and not isinstance(recording, Audio):  # noqa: F405
            if sample_rate is None:
                raise Error("sample_rate: expected the recording's rate in Hz")
            recording = Audio(recording, sample_rate)  # noqa: F405
        return speak_with(rig, text=text, recording=recording, voice=voice, **options)  # noqa: F405
