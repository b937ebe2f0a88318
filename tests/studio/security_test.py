#!/usr/bin/env python3
"""facies studio from a plain HTTP client: every request that names a file outside the project,
comes from another site or is too large is refused with the right status, and nothing is
written (CTest studio.Security). Usage: security_test.py FACIES WORK_DIR"""
import http.client
import json
import os
import shutil
import subprocess
import sys
import time

FACIES, WORK = sys.argv[1], sys.argv[2]
failures = []
checks = [0]


def check(what, condition, detail=""):
    checks[0] += 1
    if not condition:
        failures.append(f"{what}: {detail}")
        print(f"FAIL {what}: {detail}")


def start(project, *extra):
    process = subprocess.Popen([FACIES, "studio", "--port", "0", "--project", project, *extra],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    line = process.stdout.readline()
    if "http://" not in line:
        process.kill()
        sys.exit(f"facies studio printed no address: {line!r} {process.stderr.read()}")
    url = line.split()[2]
    port = int(url.split(":")[2].split("/")[0])
    return process, port, url


def request(port, method, target, body=None, headers=None, host=None):
    connection = http.client.HTTPConnection("127.0.0.1", port, timeout=20)
    connection.putrequest(method, target, skip_host=True, skip_accept_encoding=True)
    connection.putheader("Host", host if host is not None else f"127.0.0.1:{port}")
    for name, value in (headers or {}).items():
        connection.putheader(name, value)
    if body is not None:
        connection.putheader("Content-Length", str(len(body)))
    connection.endheaders()
    if body is not None:
        try:
            connection.send(body)
        except (BrokenPipeError, ConnectionResetError):
            pass
    try:
        response = connection.getresponse()
        data = response.read()
        return response.status, data, response
    except (ConnectionResetError, BrokenPipeError, http.client.RemoteDisconnected) as e:
        return 0, str(e).encode(), None
    finally:
        connection.close()


def refused(what, status, expected, data):
    check(what, status == expected, f"status {status}, expected {expected}: {data[:200]!r}")
    if status == expected and expected >= 400:
        try:
            message = json.loads(data)["error"]
            check(what + " (JSON error)", bool(message), repr(data[:200]))
        except (ValueError, KeyError):
            check(what + " (JSON error)", False, repr(data[:200]))


shutil.rmtree(WORK, ignore_errors=True)
project = os.path.join(WORK, "project")
outside = os.path.join(WORK, "outside")
os.makedirs(os.path.join(project, "scenes"))
os.makedirs(outside)
with open(os.path.join(outside, "secret.txt"), "w") as f:
    f.write("secret")
with open(os.path.join(project, "scenes", "kept.json"), "w") as f:
    f.write("{}")
os.symlink(outside, os.path.join(project, "out"))                       # a folder link out
os.symlink(os.path.join(outside, "secret.txt"), os.path.join(project, "secret.txt"))  # a file link out
timeline = {"facies_timeline": 1, "duration": 1, "fps": 30,
            "layers": [{"name": "keys", "mode": "additive", "weight": 1,
                        "tracks": [{"name": "jaw_open", "keys": [{"t": 0, "v": 0}, {"t": 1, "v": 1}]}]}]}
JSON = {"Content-Type": "application/json"}

process, port, url = start(project)
try:
    check("address on loopback", url.startswith("http://127.0.0.1:"), url)
    status, data, _ = request(port, "GET", "/api/info")
    check("info", status == 200, f"{status} {data[:100]!r}")

    # Paths that leave the project: read, write, upload.
    for target in ["/api/file?path=../outside/secret.txt",
                   "/api/file?path=%2e%2e/outside/secret.txt",
                   "/api/file?path=%2E%2E%2Foutside%2Fsecret.txt",
                   "/api/file?path=scenes/../../outside/secret.txt",
                   "/api/file?path=/etc/passwd",
                   "/api/file?path=%2fetc%2fpasswd",
                   "/api/file?path=out/secret.txt",
                   "/api/file?path=secret.txt",
                   "/api/scene?path=out/secret.txt"]:
        status, data, _ = request(port, "GET", target)
        refused("GET " + target, status, 403, data)
        check("GET " + target + " leaks nothing", b"secret" not in data.replace(b"secret.txt", b""), repr(data[:100]))
    # Static files: the page's folder only.
    for target in ["/../../../../etc/passwd", "/%2e%2e/%2e%2e/%2e%2e/etc/passwd",
                   "/three/../../../../etc/passwd", "/three/%2e%2e/%2e%2e/%2e%2e/%2e%2e/etc/passwd"]:
        status, data, _ = request(port, "GET", target)
        check("GET " + target, status in (400, 403, 404) and b"root:" not in data, f"{status} {data[:80]!r}")
    for path in ["../outside/new.json", "%2e%2e/outside/new.json", "out/new.json", "/tmp/new.json"]:
        body = json.dumps({"path": path.replace("%2e", "."), "timeline": timeline}).encode()
        status, data, _ = request(port, "POST", "/api/scene", body, JSON)
        refused("save to " + path, status, 403, data)
        status, data, _ = request(port, "PUT", "/api/file?path=" + path, b"x")
        refused("upload to " + path, status, 403, data)
        body = json.dumps({"path": path.replace("%2e", ".").replace(".json", ".csv"), "timeline": timeline}).encode()
        status, data, _ = request(port, "POST", "/api/export", body, JSON)
        refused("export to " + path, status, 403, data)
    # A capture project may name photos anywhere: one that names a file out of the project is
    # refused before anything reads it, and the head is never written out of the project.
    capture = {"facies_capture": 1, "reference_points": {}, "photos": [
        {"name": "a", "image": "../../outside/secret.txt", "points": {}}]}
    with open(os.path.join(project, "scenes", "capture.json"), "w") as f:
        json.dump(capture, f)
    for call, extra in [("/api/capture/solve", {}), ("/api/capture/reconstruct", {"output": "head.glb"})]:
        body = json.dumps({"path": "scenes/capture.json", **extra}).encode()
        status, data, _ = request(port, "POST", call, body, JSON)
        refused(call + " with a photo out of the project", status, 403, data)
    body = json.dumps({"path": "scenes/capture.json", "output": "../outside/head.glb"}).encode()
    status, data, _ = request(port, "POST", "/api/capture/reconstruct", body, JSON)
    refused("reconstruct out of the project", status, 403, data)
    status, data, _ = request(port, "PUT", "/api/file?path=secret.txt&overwrite=1", b"overwritten")
    refused("upload over a link out", status, 403, data)

    # Foreign Host (DNS rebinding), foreign Origin and cross-site fetches.
    body = json.dumps({"path": "scenes/foreign.json", "timeline": timeline}).encode()
    for what, headers, host in [("Host evil.example", JSON, "evil.example:%d" % port),
                                ("Host evil.example without port", JSON, "evil.example"),
                                ("no Host", JSON, ""),
                                ("Host of another port", JSON, "127.0.0.1:1"),
                                ("Origin evil.example", {**JSON, "Origin": "http://evil.example"}, None),
                                ("Origin null", {**JSON, "Origin": "null"}, None),
                                ("Origin of another port", {**JSON, "Origin": "http://127.0.0.1:1"}, None),
                                ("Sec-Fetch-Site cross-site", {**JSON, "Sec-Fetch-Site": "cross-site"}, None)]:
        status, data, _ = request(port, "POST", "/api/scene", body, headers, host)
        refused(what, status, 403, data)
        # A new head from another site would rebuild the rig: refused before the body is read.
        status, data, _ = request(port, "POST", "/api/head", b'{"conformation": {"face_width": 1.1}}', headers, host)
        refused(what + " (POST /api/head)", status, 403, data)
        for target in ["/api/info", "/", "/three/build/three.module.js"]:  # the page and three.js too
            status, data, _ = request(port, "GET", target, None, {k: v for k, v in headers.items() if k != "Content-Type"}, host)
            refused(what + " (GET " + target + ")", status, 403, data)
    status, data, _ = request(port, "GET", "/api/info", None, {"Origin": f"http://127.0.0.1:{port}"})
    check("own Origin", status == 200, f"{status}")
    status, data, _ = request(port, "GET", "/api/info", None, None, f"localhost:{port}")
    check("Host localhost", status == 200, f"{status}")

    # Sizes: an upload over the limit is refused before its body is read.
    big = b"0" * (17 << 20)
    status, data, _ = request(port, "PUT", "/api/file?path=big.bin", big)
    check("oversized upload", status == 413, f"status {status} {data[:100]!r}")
    status, data, _ = request(port, "POST", "/api/scene", big, JSON)
    check("oversized JSON", status == 413, f"status {status}")
    status, data, _ = request(port, "PUT", "/api/file?path=photos/small.bin", b"1234")
    check("small upload", status == 201, f"{status} {data[:100]!r}")

    # No file is overwritten unless asked.
    body = json.dumps({"path": "scenes/kept.json", "timeline": timeline}).encode()
    status, data, _ = request(port, "POST", "/api/scene", body, JSON)
    refused("save over a file", status, 409, data)
    status, data, _ = request(port, "PUT", "/api/file?path=scenes/kept.json", b"x")
    refused("upload over a file", status, 409, data)
    with open(os.path.join(project, "scenes", "kept.json")) as f:
        check("the file is kept", f.read() == "{}")

    # Bad input: 400 with a message naming the field.
    status, data, _ = request(port, "POST", "/api/deform", b"{not json", JSON)
    refused("malformed JSON", status, 400, data)
    status, data, _ = request(port, "POST", "/api/deform", json.dumps({"params": {"jaw_opn": 1}}).encode(), JSON)
    refused("unknown parameter", status, 400, data)
    check("unknown parameter named", b"jaw_opn" in data, repr(data[:200]))
    status, data, _ = request(port, "POST", "/api/deform", b"\0\0\0\0", {"Content-Type": "application/octet-stream"})
    refused("wrong pose size", status, 400, data)
    # A new head (the Pose panel's Conformation and Identity): 400 naming the field.
    status, data, _ = request(port, "POST", "/api/head", b"{not json", JSON)
    refused("head: malformed JSON", status, 400, data)
    status, data, _ = request(port, "POST", "/api/head", b'{"conformation": {}}', {"Content-Type": "text/plain"})
    refused("head: not JSON", status, 415, data)
    for what, head, field in [
            ("conformation out of range", {"conformation": {"face_width": 1.5}}, b"head.conformation.face_width"),
            ("conformation below range", {"conformation": {"nose_tip": -1}}, b"head.conformation.nose_tip"),
            ("unknown conformation", {"conformation": {"face_wdth": 1}}, b"head.conformation.face_wdth"),
            ("conformation not a number", {"conformation": {"face_width": "wide"}}, b"head.conformation.face_width"),
            ("conformation not an object", {"conformation": [1]}, b"head.conformation"),
            ("identity out of range", {"identity": [0, 9]}, b"head.identity[1]"),
            ("identity not a number", {"identity": [None]}, b"head.identity[0]"),
            ("too many identity weights", {"identity": [0] * 1000}, b"head.identity"),
            ("identity not an array", {"identity": {"0": 1}}, b"head.identity"),
            ("negative seed", {"identity_seed": -1}, b"head.identity_seed"),
            ("seed and weights", {"identity_seed": 1, "identity": [1]}, b"head.identity_seed"),
            ("unknown field", {"shape": 1}, b"head.shape"),
            ("not an object", [1, 2], b"head")]:
        status, data, _ = request(port, "POST", "/api/head", json.dumps(head).encode(), JSON)
        refused("head: " + what, status, 400, data)
        check("head: " + what + " names " + field.decode(), field in data, repr(data[:200]))
    status, data, _ = request(port, "POST", "/api/head", json.dumps({"conformation": {"face_width": 1.1}, "identity": [1, -1]}).encode(), JSON)
    reply = json.loads(data) if status == 200 else {}
    check("head: a good one", status == 200 and reply.get("identity") == [1, -1] and reply.get("build_ms", 0) > 0, f"{status} {data[:200]!r}")
    status, data, _ = request(port, "POST", "/api/head", json.dumps({"identity_seed": 3}).encode(), JSON)
    reply = json.loads(data) if status == 200 else {}
    check("head: a seed draws the weights", status == 200 and len(reply.get("identity", [])) > 10, f"{status} {data[:200]!r}")
    status, data, _ = request(port, "POST", "/api/head", b"{}", JSON)
    check("head: back to neutral", status == 200, f"{status} {data[:200]!r}")
    for voice in ["../../../../etc/passwd", "/etc/passwd", "en-us; rm -rf /", ""]:
        status, data, _ = request(port, "POST", "/api/say", json.dumps({"text": "hi", "voice": voice}).encode(), JSON)
        refused("voice " + repr(voice), status, 400, data)
    status, data, _ = request(port, "GET", "/api/file?path=scenes/missing.json")
    refused("missing file", status, 404, data)
    status, data, _ = request(port, "GET", "/api/nothing")
    refused("unknown API call", status, 404, data)
    status, data, _ = request(port, "POST", "/api/scene", b"{}", {"Content-Type": "text/plain"})
    check("form-style POST", status in (403, 415), f"{status}")

    # The good case writes where asked, and only there.
    body = json.dumps({"path": "scenes/new.json", "timeline": timeline}).encode()
    status, data, _ = request(port, "POST", "/api/scene", body, JSON)
    check("save", status == 200 and os.path.isfile(os.path.join(project, "scenes", "new.json")), f"{status} {data[:200]!r}")
finally:
    process.terminate()
    process.wait(timeout=10)

check("nothing written outside", sorted(os.listdir(outside)) == ["secret.txt"], str(os.listdir(outside)))
with open(os.path.join(outside, "secret.txt")) as f:
    check("the outside file is untouched", f.read() == "secret")
check("no big upload", not os.path.exists(os.path.join(project, "big.bin")))
leftovers = [n for _, _, files in os.walk(project) for n in files if "tmp" in n]
check("no temporary files left", not leftovers, str(leftovers))

# --host: a token on every request.
process, port, url = start(project, "--host", "127.0.0.1")
try:
    token = url.split("token=")[1] if "token=" in url else ""
    check("token in the address", len(token) == 32, url)
    status, data, _ = request(port, "GET", "/api/info")
    refused("no token", status, 403, data)
    status, data, _ = request(port, "GET", "/api/info?token=" + "0" * 32)
    refused("wrong token", status, 403, data)
    status, data, _ = request(port, "GET", "/api/info", None, {"X-Facies-Token": token})
    check("token header", status == 200, f"{status}")
    status, data, response = request(port, "GET", "/?token=" + token)
    cookie = response.getheader("Set-Cookie", "") if response else ""
    check("page with token", status == 200 and "HttpOnly" in cookie and "SameSite=Strict" in cookie, f"{status} {cookie}")
    status, data, _ = request(port, "GET", "/api/info", None, {"Cookie": "facies_token=" + token})
    check("token cookie", status == 200, f"{status}")
finally:
    process.terminate()
    process.wait(timeout=10)

if failures:
    print(f"{len(failures)} failures")
    sys.exit(1)
print(f"{checks[0]} checks: all refused as they should be")
