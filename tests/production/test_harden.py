"""security.harden on a bare Flask server: the signing key, the body cap, the error page."""

from __future__ import annotations

from flask import Flask, request

from security import MAX_REQUEST_BYTES, SECURITY_HEADERS, content_security_policy, harden


def make(monkeypatch, secret: str | None) -> Flask:
    if secret is None:
        monkeypatch.delenv("DASH_SECRET_KEY", raising=False)
    else:
        monkeypatch.setenv("DASH_SECRET_KEY", secret)
    server = Flask("t")

    @server.route("/boom")
    def boom():
        raise RuntimeError("secret internals /srv/app.py")

    @server.route("/ok", methods=["GET", "POST"])
    def ok():
        return f"{len(request.get_data())}"  # Dash's dispatch reads the body the same way

    return harden(server)


def test_dash_secret_key_becomes_the_servers_signing_key(monkeypatch):
    assert make(monkeypatch, "shared-by-every-host").secret_key == "shared-by-every-host"
    assert make(monkeypatch, None).secret_key is None  # Dash then keeps a random key in its result store


def test_an_error_is_a_plain_500_with_the_headers_and_no_internals(monkeypatch):
    client = make(monkeypatch, None).test_client()
    response = client.get("/boom")
    assert response.status_code == 500
    assert "secret internals" not in response.text and "RuntimeError" not in response.text
    assert all(response.headers[k] == v for k, v in SECURITY_HEADERS.items())
    assert client.get("/missing").status_code == 404


def test_the_cap_is_exact(monkeypatch):
    client = make(monkeypatch, None).test_client()
    assert client.post("/ok", data=b"x" * MAX_REQUEST_BYTES).status_code == 200
    assert client.post("/ok", data=b"x" * (MAX_REQUEST_BYTES + 1)).status_code == 413


def test_a_bare_server_gets_the_strict_policy_without_any_inline_script(monkeypatch):
    response = make(monkeypatch, None).test_client().get("/ok")
    policy = response.headers["Content-Security-Policy"]
    assert policy == content_security_policy()
    assert "script-src 'self';" in policy and "unsafe-eval" not in policy


def test_the_dash_apps_inline_scripts_are_allowed_by_their_hash(inerterlab_app):
    response = inerterlab_app.server.test_client().get("/explorer")
    assert response.headers["Content-Security-Policy"] == content_security_policy(inerterlab_app.csp_hashes())
    assert "'sha256-" in response.headers["Content-Security-Policy"]


def test_the_development_server_answers_a_link_too_long_with_a_page_that_says_so():
    # Issue 22: a 200,000-character network= got http.server's bare 414 page from `python app.py`.
    import threading

    from werkzeug.serving import make_server

    from security import dev_request_handler
    from tests.conftest import free_port

    app = Flask("t")
    app.add_url_rule("/ride", "ride", lambda: "ride")
    server = make_server("127.0.0.1", free_port(), app, threaded=True, request_handler=dev_request_handler())
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        base = f"http://127.0.0.1:{server.port}"
        import requests

        assert requests.get(f"{base}/ride?network=AAAA", timeout=10).text == "ride"
        response = requests.get(f"{base}/ride?network={'A' * 200_000}", timeout=10)
        assert response.status_code == 414 and response.headers["Content-Type"].startswith("text/html")
        assert "This link is too long to open" in response.text and 'href="/"' in response.text
        assert requests.get(f"{base}/ride", timeout=10).text == "ride"  # the server keeps serving
    finally:
        server.shutdown()
        thread.join(timeout=10)
