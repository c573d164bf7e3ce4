"""``python -m ledlib`` against a hostile user: output paths, signals, memory, help, bad input."""

import contextlib
import os
import re
import signal
import socket
import stat
import subprocess
import sys
import textwrap
import threading
import time
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

import ledlib.cases
from ledlib import bench, cli
from ledlib.cases import CSV_COLUMNS
from ledlib.errors import LedlibError
from ledlib.files import MAX_INPUT_BYTES, resolve
from ledlib.outputs import TEMP_PREFIX, TEMP_SUFFIX, check_output_path, check_output_target, write_text_safely
from ledlib.validate import available_memory_bytes

ROOT = Path(__file__).resolve().parent.parent
PYTHON = sys.executable


def temp_files(*folders):
    return sorted(p.name for folder in folders for p in Path(folder).iterdir() if p.name.endswith(".tmp"))


def one_line_error(capsys):
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1 and "Traceback" not in err, err
    return err


@pytest.fixture
def no_build(monkeypatch):
    """Any check that must come before the (slow) computation fails the test if it comes after."""
    def build_case(*args, **kwargs):
        raise AssertionError("build_case ran before the arguments were checked")
    monkeypatch.setattr(ledlib.cases, "build_case", build_case)


# 1. Output paths -------------------------------------------------------------------------------

def test_csv_to_standard_output_is_pure_csv(capsys):
    assert cli.main(["case", "1", "--csv", "-"]) == 0
    captured = capsys.readouterr()
    lines = captured.out.splitlines()
    assert lines[0] == ",".join(CSV_COLUMNS)
    rows = np.array([[float(x) for x in line.split(",")] for line in lines[1:]])
    assert rows.shape == (748, len(CSV_COLUMNS)) and np.isfinite(rows).all()
    assert "peak |T|" in captured.err and "wrote 748 rows" in captured.err
    assert not Path("-").exists()


def test_csv_through_a_symlink_writes_its_target_and_keeps_the_link(tmp_path, capsys):
    links, data = tmp_path / "links", tmp_path / "data"
    links.mkdir()
    data.mkdir()
    real = data / "real.csv"
    real.write_text("old\n")
    link = links / "case.csv"
    link.symlink_to(real)
    dangling = links / "new.csv"
    dangling.symlink_to(data / "made.csv")
    assert cli.main(["case", "1", "--csv", str(link)]) == 0
    assert cli.main(["case", "1", "--csv", str(dangling)]) == 0
    assert link.is_symlink() and os.readlink(link) == str(real)
    assert dangling.is_symlink() and (data / "made.csv").read_text() == real.read_text()
    assert real.read_text().startswith("t_s,q1,")
    assert sorted(p.name for p in data.iterdir()) == ["made.csv", "real.csv"] and temp_files(links) == []


def test_csv_into_a_fifo_writes_straight_through(tmp_path, capsys):
    fifo = tmp_path / "pipe.csv"
    os.mkfifo(fifo)
    received = []
    reader = threading.Thread(target=lambda: received.append(fifo.read_bytes()), daemon=True)
    reader.start()
    try:
        assert cli.main(["case", "1", "--csv", str(fifo)]) == 0
    finally:
        reader.join(10)  # the reader may still be reading what was written: let it finish first
        if reader.is_alive() and stat.S_ISFIFO(os.stat(fifo).st_mode):  # the writer never came: unblock it
            with contextlib.suppress(OSError):  # without blocking: a reader that just left is no partner
                os.close(os.open(fifo, os.O_WRONLY | os.O_NONBLOCK))
            reader.join(10)
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)  # not replaced by a regular file
    assert received and received[0].decode().splitlines()[0] == ",".join(CSV_COLUMNS)
    assert [p.name for p in tmp_path.iterdir()] == ["pipe.csv"]


def test_csv_with_a_long_name_the_folder_accepts(tmp_path, capsys):
    name = "c" * 246 + ".csv"  # 250 bytes: the OS takes it, a temp name built from it would not
    assert cli.main(["case", "direct", "--csv", str(tmp_path / name)]) == 0
    assert [p.name for p in tmp_path.iterdir()] == [name]


def test_csv_keeps_the_mode_of_an_existing_file(tmp_path, capsys):
    target = tmp_path / "out.csv"
    target.write_text("old\n")
    target.chmod(0o640)
    assert cli.main(["case", "direct", "--csv", str(target)]) == 0
    assert stat.S_IMODE(target.stat().st_mode) == 0o640 and target.read_text().startswith("t_s,")


@pytest.mark.parametrize("failure", [OSError("disk full (simulated)"), KeyboardInterrupt()], ids=type)
def test_writer_leaves_no_temp_file_and_the_old_content(tmp_path, failure):
    target = tmp_path / "out.txt"
    target.write_text("old\n")
    seen = []

    def write(handle):
        seen.extend(p.name for p in tmp_path.iterdir() if p.name != "out.txt")
        handle.write("new, half written")
        raise failure

    with pytest.raises(type(failure)):
        write_text_safely(target, write)
    assert len(seen) == 1 and re.fullmatch(re.escape(TEMP_PREFIX) + r"\w+" + re.escape(TEMP_SUFFIX), seen[0])
    assert target.read_text() == "old\n" and [p.name for p in tmp_path.iterdir()] == ["out.txt"]


def unwritable_folder(tmp_path):
    """A folder this process cannot create files in, whoever it runs as."""
    if os.geteuid() != 0:
        folder = tmp_path / "locked"
        folder.mkdir(mode=0o555)
        return folder
    if not Path("/proc/self").exists():
        pytest.skip("running as root without /proc: no folder root cannot write to")
    return Path("/proc")  # root passes every permission check, but /proc takes no new file


@pytest.mark.parametrize("make, needle", [
    (lambda tmp: tmp / "no" / "such" / "out.csv", "does not exist"),
    (lambda tmp: tmp, "is a directory"),
    (lambda tmp: "", "empty"),
    (lambda tmp: f"{tmp}/out.csv/", "names a folder"),
    (lambda tmp: tmp / ("c" * 300 + ".csv"), "longer than"),
    (lambda tmp: unwritable_folder(tmp) / "out.csv", "folder"),
    (lambda tmp: (tmp / "file.txt", (tmp / "file.txt").write_text("x"))[0] / "out.csv", "not a folder"),
], ids=["missing-folder", "directory", "empty", "trailing-slash", "name-too-long", "unwritable", "under-a-file"])
def test_bad_csv_paths_are_refused_before_the_computation(tmp_path, capsys, no_build, make, needle):
    target = make(tmp_path)
    before = sorted(p.name for p in tmp_path.iterdir())
    assert cli.main(["case", "1", "--csv", str(target)]) == 2   # no_build: refused before the case is built
    err = one_line_error(capsys)
    assert err.startswith("error: --csv") and needle in err
    assert sorted(p.name for p in tmp_path.iterdir()) == before


def test_csv_may_not_overwrite_an_input_file(tmp_path, capsys, no_build):
    robot = tmp_path / "arm.toml"
    text = resolve("data/robots/paper_arm.toml").read_text()
    robot.write_text(text)
    link = tmp_path / "link.csv"
    link.symlink_to(robot)
    for target in (robot, link):
        assert cli.main(["case", "1", "--robot", str(robot), "--csv", str(target)]) == 2
        assert "is the --robot file" in one_line_error(capsys)
    assert robot.read_text() == text
    before = {p: p.read_bytes() for p in resolve("data/robots/paper_arm.toml").parent.iterdir() if p.is_file()}
    for data_file in [*before, resolve("data/robots") / "new.csv"]:  # any path in data/, a new file too
        assert cli.main(["case", "1", "--robot", str(robot), "--csv", str(data_file)]) == 2
        assert "inside the project's data folder" in one_line_error(capsys)
    assert {p: p.read_bytes() for p in before} == before and not (resolve("data/robots") / "new.csv").exists()


def test_check_output_path_refuses_a_link_loop_a_socket_and_a_block_device(tmp_path):
    (tmp_path / "a").symlink_to(tmp_path / "b")
    (tmp_path / "b").symlink_to(tmp_path / "a")
    with pytest.raises(LedlibError, match="loop of symbolic links"):
        check_output_path(tmp_path / "a")
    sock = socket.socket(socket.AF_UNIX)
    try:
        sock.bind(str(tmp_path / "s.csv"))
        with pytest.raises(LedlibError, match="is a socket"):
            check_output_path(tmp_path / "s.csv")
    finally:
        sock.close()
    try:  # a block device node of its own (root may make one; opening it is not needed)
        os.mknod(tmp_path / "disk.csv", stat.S_IFBLK | 0o600, os.makedev(7, 0))
    except (PermissionError, AttributeError):
        pytest.skip("cannot make a block device node here")
    with pytest.raises(LedlibError, match="block device"):
        check_output_path(tmp_path / "disk.csv")


# 2. Interrupted writes -------------------------------------------------------------------------

SLOW_WRITE = textwrap.dedent("""\
    import signal, sys, time
    # Ctrl-C as a terminal delivers it: a shell starts background jobs with SIGINT ignored, and Python then
    # installs no KeyboardInterrupt for it (a CI runner may launch the tests so)
    signal.signal(signal.SIGINT, signal.default_int_handler)
    import ledlib.outputs
    from ledlib.cli import main

    real = ledlib.outputs.os.fsync

    def slow_fsync(descriptor):  # the CSV is in the temp file, not yet on disk nor renamed
        print("writing", file=sys.stderr, flush=True)
        time.sleep(60)
        real(descriptor)

    ledlib.outputs.os.fsync = slow_fsync
    sys.exit(main(["case", "1", "--csv", sys.argv[1]]))
""")


@pytest.mark.parametrize("signum, status, message", [
    (signal.SIGTERM, 143, "error: interrupted by SIGTERM"),
    (signal.SIGHUP, 129, "error: interrupted by SIGHUP"),
    (signal.SIGINT, 130, "error: interrupted"),
], ids=["SIGTERM", "SIGHUP", "SIGINT"])
def test_a_signal_during_the_csv_write_leaves_no_temp_file(tmp_path, signum, status, message):
    target = tmp_path / "out.csv"
    target.write_text("old\n")
    script = tmp_path / "slow.py"
    script.write_text(SLOW_WRITE)
    child = subprocess.Popen([PYTHON, str(script), str(target)], cwd=ROOT, stderr=subprocess.PIPE,
                             stdout=subprocess.DEVNULL, text=True, env={**os.environ, "PYTHONPATH": str(ROOT)})
    try:
        assert child.stderr.readline() == "writing\n"  # the summary went to stdout; now inside the write
        assert len(temp_files(tmp_path)) == 1
        child.send_signal(signum)
        err = child.stderr.read()
        assert child.wait(30) == status
    finally:
        child.kill()
    assert err == message + "\n"
    assert temp_files(tmp_path) == [] and target.read_text() == "old\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.csv", "slow.py"]


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGHUP], ids=lambda s: signal.Signals(s).name)
def test_main_turns_a_signal_into_one_line_and_128_plus_its_number(monkeypatch, capsys, signum):
    def build_case(*args, **kwargs):
        os.kill(os.getpid(), signum)
        time.sleep(5)  # the handler interrupts this
        raise AssertionError("the signal did not stop the run")

    monkeypatch.setattr(ledlib.cases, "build_case", build_case)
    before = signal.getsignal(signum)
    assert cli.main(["case", "1"]) == 128 + signum   # had the signal not stopped the sleep, build_case would raise
    assert capsys.readouterr().err == f"error: interrupted by {signal.Signals(signum).name}\n"
    assert signal.getsignal(signum) is before  # main put the old handler back


def test_ctrl_c_is_one_line_and_status_130(monkeypatch, capsys):
    def build_case(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(ledlib.cases, "build_case", build_case)
    assert cli.main(["case", "1"]) == 130
    assert capsys.readouterr().err == "error: interrupted\n"


def test_closed_standard_output_ends_quietly_with_sigpipe_status():
    child = subprocess.Popen([PYTHON, "-m", "ledlib", "case", "1", "--csv", "-"], cwd=ROOT,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert child.stdout.readline().startswith("t_s,")
        child.stdout.close()  # like `| head -1`
        err = child.stderr.read()
        assert child.wait(30) == 128 + signal.SIGPIPE
    finally:
        child.kill()
    assert "Traceback" not in err and "Exception ignored" not in err and "error:" not in err


# 3. Memory of the benchmark --------------------------------------------------------------------

def test_bench_refuses_samples_that_do_not_fit_in_memory(monkeypatch, capsys):
    def benchmark(*args, **kwargs):
        raise AssertionError("the benchmark ran before its memory was checked")
    monkeypatch.setattr(bench, "benchmark", benchmark)
    assert cli.main(["bench", "--samples", "100000000000"]) == 2
    err = one_line_error(capsys)
    assert "40000.1 GB" in err and "available" in err and "--samples" in err


def test_bench_without_meminfo_uses_a_fixed_cap(monkeypatch, capsys):
    monkeypatch.setattr(bench, "available_memory_bytes", lambda meminfo="/proc/meminfo": None)
    samples = (bench.FALLBACK_LIMIT_BYTES // bench.BYTES_PER_SAMPLE) + 1
    assert cli.main(["bench", "--samples", str(samples)]) == 2
    assert "cannot be read" in one_line_error(capsys)
    bench.check_benchmark_size(1000)  # small counts still run


def test_available_memory_is_read_from_meminfo(tmp_path):
    meminfo = tmp_path / "meminfo"
    meminfo.write_text("MemTotal:       16000000 kB\nMemFree:  100 kB\nMemAvailable:    8000000 kB\n")
    assert available_memory_bytes(meminfo) == 8_000_000 * 1024
    meminfo.write_text("MemTotal:       16000000 kB\n")
    assert available_memory_bytes(meminfo) is None


def test_bench_memory_estimate_covers_what_it_uses():
    samples = 30_000
    bench.benchmark(samples=200, repeat=1)  # imports and compiled code outside the measurement
    tracemalloc.start()
    try:
        bench.benchmark(samples=samples, repeat=1)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak <= bench.benchmark_memory_bytes(samples)
    assert bench.benchmark_memory_bytes(10**6) < 10 * 345e6  # not absurdly high either (345 MB measured)


@pytest.mark.parametrize("argv, needle", [
    (["bench", "--samples", "0"], "--samples"),
    (["bench", "--samples", "-3"], "--samples"),
    (["bench", "--repeat", "0"], "--repeat"),
])
def test_bench_counts_must_be_positive(capsys, argv, needle):
    assert cli.main(argv) == 2
    assert needle in one_line_error(capsys)


def test_benchmark_itself_checks_its_counts():
    for samples in (0, 2.5, True, 10**15):
        with pytest.raises(LedlibError, match="samples"):
            bench.benchmark(samples=samples, repeat=1)


# 4. Help ---------------------------------------------------------------------------------------

RST = re.compile(r"``|:(mod|func|class|data|meth|attr|ref):|`_")


def help_text(capsys, argv):
    with pytest.raises(SystemExit) as stop:
        cli.main([*argv, "--help"])
    assert stop.value.code == 0
    return capsys.readouterr().out


def subparsers():
    parser = cli.build_parser()
    (action,) = [a for a in parser._actions if a.dest == "command"]
    return action.choices


@pytest.mark.parametrize("command", list(cli.COMMANDS))
def test_help_of_every_command_is_plain_text_with_its_options_and_statuses(capsys, command):
    text = help_text(capsys, [command])
    assert not RST.search(text), RST.search(text)
    for action in subparsers()[command]._actions:
        for option in action.option_strings:
            assert option in text
        assert action.help and action.help in " ".join(text.split())
    assert "exit status" in text and "130" in text and "128+N" in text


def test_top_help_lists_every_command(capsys):
    text = help_text(capsys, [])
    assert not RST.search(text)
    assert all(name in text for name in cli.COMMANDS) and "exit status" in text


# 5. Bad arguments and files --------------------------------------------------------------------

def _file(name, content):
    def make(tmp):
        path = tmp / name
        path.write_bytes(content)
        return path
    return make


@pytest.mark.parametrize("option, make, needle", [
    ("--move-time", lambda tmp: "nan", "move time"),
    ("--move-time", lambda tmp: "-1", "move time"),
    ("--move-time", lambda tmp: "inf", "move time"),
    ("--move-time", lambda tmp: "1e12", "move_time_s = 1e+12 s"),
    ("--move-time", lambda tmp: "1e-300", "move time"),
    ("--robot", lambda tmp: tmp / "missing.toml", "file not found"),
    ("--robot", lambda tmp: tmp, "is a directory"),
    ("--robot", _file("empty.toml", b""), "links"),
    ("--robot", _file("latin1.toml", b"name = 'bra\xe7o'\n"), "UTF-8"),
    ("--robot", lambda tmp: "/dev/null", "not a regular file"),
    ("--robot", _file("big.toml", b"#" * (MAX_INPUT_BYTES["TOML"] + 1)), "bytes"),
    ("--workcell", lambda tmp: tmp / "missing.toml", "file not found"),
    ("--workcell", lambda tmp: tmp, "is a directory"),
    ("--workcell", _file("bad.toml", b"[[["), "TOML"),
], ids=["nan", "negative", "inf", "huge", "tiny", "robot-missing", "robot-dir", "robot-empty",
        "robot-not-utf8", "robot-device", "robot-huge", "workcell-missing", "workcell-dir", "workcell-bad"])
def test_bad_arguments_and_files_give_one_line_and_status_2(tmp_path, capsys, option, make, needle):
    value = str(make(tmp_path))
    assert cli.main(["case", "1", option, value]) == 2
    err = one_line_error(capsys)
    assert needle in err and (value in err or option == "--move-time"), err


@pytest.mark.parametrize("argv", [
    ["case", "1", "--move-time", "abc"],
    ["bench", "--samples", "1.5"],
    ["bench", "--samples"],
    ["case"],
    [],
])
def test_argparse_errors_are_status_2_without_traceback(capsys, argv):
    with pytest.raises(SystemExit) as stop:
        cli.main(argv)
    err = capsys.readouterr().err
    assert stop.value.code == 2 and "Traceback" not in err and err.splitlines()[-1].startswith("python -m ledlib")


def test_no_traceback_from_the_real_command_line(tmp_path):
    run = subprocess.run([PYTHON, "-m", "ledlib", "case", "1", "--robot", str(tmp_path)], cwd=ROOT,
                         capture_output=True, text=True, timeout=60)
    assert run.returncode == 2 and run.stdout == ""
    assert run.stderr == f"error: --robot {tmp_path}: is a directory, not a TOML file\n"


# 6. The README's command-line section ---------------------------------------------------------

def readme_command_line():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    return readme.split("## Command line\n", 1)[1].split("\n## ", 1)[0], readme


def test_readme_commands_run_from_a_fresh_clone_as_written():
    import shlex

    section, readme = readme_command_line()
    (block,) = re.findall(r"```bash\n(.*?)```", section, flags=re.S)
    lines = [line.split("  #")[0].strip() for line in block.strip().splitlines()]
    assert "python3 -m venv .venv" in readme.split("## Quickstart", 1)[1]  # what makes .venv/bin/python
    for line in lines:
        words = shlex.split(line.split(">")[0].split("|")[0])
        assert words[:3] == [".venv/bin/python", "-m", "ledlib"], line
        if "--help" not in words:
            args = cli.build_parser().parse_args(words[3:])
            if args.command == "case":
                check_output_target(args.csv or "-")
                for path in (args.robot, args.workcell):
                    assert resolve(path).is_file(), line


def test_readme_documents_standard_output_statuses_and_columns():
    section, _ = readme_command_line()
    assert "--csv -" in section and "standard error" in section
    for status in ("| 0 |", "| 2 |", "| 130 |", "| 128+N |"):
        assert status in section
    table = section.split("| columns | unit |", 1)[1]
    named = set(re.findall(r"`(\w+)`", table))
    for first, last in re.findall(r"`(\w+?)1\.\.\1(\d+)`", table):
        named |= {f"{first}{i}" for i in range(1, int(last) + 1)}
    named |= {f"D{i}{j}" for i in range(1, 5) for j in range(1, 5)}  # D11..D44, row-major
    assert set(CSV_COLUMNS) <= named


def test_csv_into_a_fifo_nobody_reads_is_one_line_not_a_hang(tmp_path, capsys):
    fifo = tmp_path / "pipe.csv"
    os.mkfifo(fifo)
    assert cli.main(["case", "1", "--csv", str(fifo)]) == 2  # before: the open waited for a reader for ever
    err = capsys.readouterr().err.strip()
    assert err.endswith("cannot write to it: no process is reading this FIFO") and "\n" not in err, err
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode) and [p.name for p in tmp_path.iterdir()] == ["pipe.csv"]


def test_standard_output_named_twice_is_refused_before_the_work():
    # a real process: under pytest sys.stdout is not file descriptor 1, so '-' and /dev/stdout differ there
    run = subprocess.run([sys.executable, "-m", "ledlib", "size", "--csv", "/dev/stdout", "--report", "-"],
                         capture_output=True, text=True, timeout=120, check=False)
    assert run.returncode == 2 and run.stdout == "", run  # before: both written, interleaved, to one stream
    assert run.stderr.strip() == ("error: --report -: standard output is already the --csv output; give "
                                  "one of them a file")


def test_csv_to_dev_stdout_onto_a_pipe():
    # /dev/stdout -> /proc/self/fd/1 -> 'pipe:[…]', no path: it was refused as a missing folder
    run = subprocess.run([sys.executable, "-m", "ledlib", "case", "1", "--csv", "/dev/stdout"],
                         capture_output=True, text=True, timeout=120, check=False)
    assert run.returncode == 0, run.stderr
    assert run.stdout.splitlines()[0] == ",".join(CSV_COLUMNS)
