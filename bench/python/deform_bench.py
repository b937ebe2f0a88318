"""rig.deform from Python against the same C++ Rig::Deform, timed in one process, and a 60 s
timeline sampled to NumPy against the C++ sampler (docs/performance.md, "Python").

    PYTHONPATH=build/python python3 bench/python/deform_bench.py [--repeats N]

Each number is a median of single calls (perf_counter_ns around each), so a descheduled call
on a shared machine does not move it. The overhead is the median of paired differences: one
C++ Rig::Deform timed inside C++ (facies._facies._time_deform, no Python in the timed span),
then one Python call timed around it, again and again; each pair's difference is one sample,
so both calls of a pair see the same machine (caches, clock, neighbours).
"""

import argparse
import statistics
import time

import numpy as np

import facies
from facies import _facies


def median_call(fn, calls):
    samples = []
    for _ in range(calls):
        start = time.perf_counter_ns()
        fn()
        samples.append(time.perf_counter_ns() - start)
    return statistics.median(samples) * 1e-9


def sixty_second_timeline(rig):
    """What a minute of animation looks like: speech when the build speaks (a minute of text,
    its life layer and expression), else keys on every muscle, the jaw and blinks."""
    if facies.with_speech:
        text = " ".join(["The quick brown fox jumps over the lazy dog, and the dog does not mind."] * 12)
        said = facies.speak(text, emotions={"happiness": 0.4})
        timeline = said.timeline
        timeline.duration = 60.0
        return timeline, f"speech ({said.duration:.1f} s said, {sum(len(t.keys) for l in timeline.layers for t in l.tracks)} keys)"
    t = np.arange(0.0, 60.0, 0.1)
    tracks = [facies.Track(name, t, 0.5 + 0.5 * np.sin(t * (i + 1) * 0.3), "cubic")
              for i, name in enumerate(rig.param_names[:40])]
    return facies.Timeline(60.0, 30.0, [facies.Layer("keys", tracks=tracks),
                                        facies.life_layer(60.0)]), "keys"


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--pairs", type=int, default=1000, help="(C++, Python) pairs per case")
    args = parser.parse_args()

    rig = facies.default_rig()
    params = (0.4 * rig.limits[:, 1]).astype(np.float32)
    params[rig.find_param("jaw_open")] = 0.5
    by_name = {name: float(v) for name, v in zip(rig.param_names, params) if v != 0}
    out = rig.deform(params)
    foreign = np.empty_like(out)

    cases = {
        "deform(params, out=own buffer)": lambda: rig.deform(params, out=out),
        "deform(params) (new array)": lambda: rig.deform(params),
        "deform(params, out=numpy array)": lambda: rig.deform(params, out=foreign),
        "deform({name: value})": lambda: rig.deform(by_name),
    }
    # The binding's own cost, where the C++ work is next to nothing: the same rig restricted to
    # 16 vertices (Rig.restrict: the same parameters and stages on those vertices alone).
    small = rig.restrict(list(range(0, rig.num_vertices, rig.num_vertices // 16))[:16])
    small_out = small.deform(params)
    small_cases = {
        "deform(params, out=own buffer)": lambda: small.deform(params, out=small_out),
        "deform(params) (new array)": lambda: small.deform(params),
        "deform({name: value})": lambda: small.deform(by_name),
    }
    small_cpp = _facies._time_deform(small, params, 20000)
    print(f"Rig restricted to {small.num_vertices} vertices: C++ Rig::Deform median "
          f"{small_cpp * 1e6:.2f} us a call")
    for name, fn in small_cases.items():
        t = statistics.median([median_call(fn, 2000) for _ in range(5)])
        print(f"  {name:34s} {t * 1e6:6.2f} us a call: overhead {(t - small_cpp) * 1e6:5.2f} us")

    cpp = []
    print(f"Rig::Deform, default rig on the built-in head ({rig.num_vertices} vertices, "
          f"{rig.num_params} params), {args.pairs} pairs per case:")
    for name, fn in cases.items():
        overheads, calls = [], []
        for _ in range(args.pairs):
            c = _facies._time_deform(rig, params, 1)
            start = time.perf_counter_ns()
            fn()
            t = (time.perf_counter_ns() - start) * 1e-9
            cpp.append(c)
            calls.append(t)
            overheads.append(t - c)
        q = statistics.quantiles(overheads, n=4)
        print(f"  {name:34s} {statistics.median(calls) * 1e6:7.1f} us a call, overhead median "
              f"{statistics.median(overheads) * 1e6:5.2f} us (quartiles {q[0] * 1e6:.2f} .. "
              f"{q[2] * 1e6:.2f})")
    print(f"  C++ alone: median {statistics.median(cpp) * 1e6:.1f} us a call")

    timeline, kind = sixty_second_timeline(rig)
    sampler = facies.TimelineSampler(timeline, rig)
    for fps in (30.0, 60.0):
        frames = sampler.sample_frames(fps)
        py_s = statistics.median(
            [median_call(lambda: sampler.sample_frames(fps), 5) for _ in range(5)])
        cpp_s = _facies._time_sample_frames(timeline, rig, fps, 25)
        print(f"60 s timeline ({kind}) at {fps:.0f} fps -> {frames.shape} {frames.dtype}: "
              f"Python sample_frames {py_s * 1e3:.2f} ms, C++ SampleFrames {cpp_s * 1e3:.2f} ms")


if __name__ == "__main__":
    main()
