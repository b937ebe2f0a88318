"""Speech from Python: speak() gives the audio as an array, its rate, phonemes, visemes and a
timeline, the same as the C++ Speak bit for bit; from a recording with or without transcript."""

import numpy as np
import pytest

import facies
from conftest import read_f32

pytestmark = pytest.mark.skipif(not facies.with_speech, reason="built without speech")


@pytest.fixture(scope="module")
def hello():
    return facies.speak("Hello there.")


def test_speak_gives_arrays(hello):
    assert hello.sample_rate == 22050
    assert hello.samples.dtype == np.float32 and hello.samples.ndim == 1
    assert hello.duration == pytest.approx(len(hello.samples) / 22050)
    assert np.abs(hello.samples).max() > 0.05
    ipa = [p.ipa for p in hello.phonemes if not p.is_pause]
    assert ipa and all(a.end <= b.start + 1e-9 for a, b in zip(hello.phonemes, hello.phonemes[1:]))
    assert {s.viseme for s in hello.visemes} <= set(facies.viseme_names())
    assert [layer.name for layer in hello.timeline.layers][-1] == "speech"
    # The samples are a view of the result's own memory, not a copy.
    assert hello.samples.__array_interface__["data"][0] == \
        hello.audio.samples.__array_interface__["data"][0]


def test_speak_equals_cpp_bit_for_bit(rig, hello, reference, tmp_path):
    reference("speak", "Hello there.", "en-us", tmp_path / "audio.f32", tmp_path / "frames.f32")
    audio = read_f32(tmp_path / "audio.f32")
    assert np.array_equal(hello.samples.view(np.uint32), audio.view(np.uint32))
    frames = read_f32(tmp_path / "frames.f32").reshape(-1, rig.num_params)
    assert np.array_equal(hello.timeline.sample(rig, fps=30).view(np.uint32), frames.view(np.uint32))


def test_speak_options_and_errors(rig):
    german = facies.speak("Guten Tag.", voice="de", life=False, emotions={"happiness": 0.5})
    assert [layer.name for layer in german.timeline.layers] == ["expression", "speech"]
    with pytest.raises(facies.Error, match="voice"):
        facies.speak("Hello.", voice="xx-nope")
    with pytest.raises(facies.Error, match="happy"):
        facies.speak("Hello.", emotions={"happy": 1.0})
    with pytest.raises(facies.Error):
        facies.speak("...")
    with pytest.raises(facies.Error, match="sample_rate"):
        facies.speak("Hello.", recording=np.zeros(100))


def test_from_a_recording_with_and_without_transcript(hello, tmp_path):
    facies.write_wav(hello.audio, tmp_path / "hello.wav")
    aligned = facies.speak("Hello there.", recording=tmp_path / "hello.wav")
    assert aligned.alignment is not None and aligned.sample_rate == 22050
    assert len(aligned.samples) == len(hello.samples)
    recognised = facies.speak(recording=hello.samples, sample_rate=hello.sample_rate)
    assert recognised.recognition is not None and recognised.recognition["phones"]
    assert recognised.timeline.duration == pytest.approx(hello.duration, abs=0.05)
    # A dialog guides the words; it is for a recording alone.
    hinted = facies.speak(recording=hello.audio, dialog="Hello there.")
    words = [w[0] for w in hinted.recognition["words"] if w[0] != "SIL"]
    assert "there" in words  # espeak-ng's default voice: "hello" is heard as "oh"
    with pytest.raises(facies.Error, match="dialog"):
        facies.speak("Hello there.", recording=hello.audio, dialog="Hello.")


def test_animation_with_speech_writes_mouth_cues(rig, hello, tmp_path):
    animation = hello.to_animation()
    assert animation.has_speech
    files, _ = facies.write_animation(animation, rig, tmp_path / "hello.tsv")
    assert files[0].endswith("hello.tsv")
    files, _ = facies.write_animation(animation, rig, tmp_path / "hello.glb")
    assert str(tmp_path / "hello.wav") in files  # the sound beside it
