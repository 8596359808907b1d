"""The installed slave as a unit of Type=notify runs it (tests/scripts/package_test.sh): NOTIFY_SOCKET set to
a datagram socket of ours, stderr a file that JOURNAL_STREAM names. READY=1 must come when the port already
accepts, STOPPING=1 on SIGTERM, and every log line must start with its syslog priority (<6> for info).
  /usr/bin/python3 notify_check.py SLAVE CONFIG PORT"""
import os
import socket
import subprocess
import sys
import tempfile

slave, config, port = sys.argv[1], sys.argv[2], int(sys.argv[3])
work = tempfile.mkdtemp()
notify = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
notify.bind(os.path.join(work, "notify"))
notify.settimeout(30)
with open(os.path.join(work, "stderr"), "w") as log:
    stream = os.fstat(log.fileno())
    env = dict(os.environ, NOTIFY_SOCKET=os.path.join(work, "notify"),
               JOURNAL_STREAM=f"{stream.st_dev}:{stream.st_ino}")
    daemon = subprocess.Popen([slave, "--config", config, "--listen", f"127.0.0.1:{port}"], env=env,
                              stdout=log, stderr=log)
    try:
        ready = notify.recv(4096).decode()
        socket.create_connection(("127.0.0.1", port), timeout=5).close()  # listening when it said so
        daemon.terminate()
        stopping = notify.recv(4096).decode()
        status = daemon.wait(20)
    finally:
        if daemon.poll() is None:
            daemon.kill()
text = open(os.path.join(work, "stderr")).read()
lines = text.splitlines()
assert ready.startswith(f"READY=1\nSTATUS=serving scalpel_skin on 127.0.0.1:{port} at 1000 Hz"), ready
assert stopping == "STOPPING=1", stopping
assert status == 0, f"exit {status}"
assert lines and all(line[:3] in ("<6>", "<4>", "<3>", "<7>") for line in lines), text
assert any(line.startswith("<6>[slave] info serving scalpel_skin") for line in lines), text
print(f"notify: {ready!r}, then {stopping!r}; journal lines like {lines[0]!r}")
