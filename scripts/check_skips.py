#!/usr/bin/env python3
"""Fails when ctest skipped a test this machine should have run.

Usage: scripts/check_skips.py CTEST_OUTPUT_LOG [SHARED_DATA_DIR]

Reads ctest's console output (scripts/test.sh tees it to a file) and takes
the skipped tests from its summary ("The following tests did not run:",
one "<n> - <name> (Skipped)" line each). Each known skip is expected only
while its condition holds on this machine (no root, no user-mode Linux, no
shared data, ...); a skip whose condition does not hold, or a skip nobody
listed here, is an error: a test that silently stopped testing.
"""
import os
import re
import shutil
import subprocess
import sys

SUMMARY = "The following tests did not run:"
LINE = re.compile(r"^\s*\d+\s+-\s+(?P<name>\S.*?)\s+\((?P<why>[^)]*)\)\s*$")
# The progress line of each test: "  3/90 Test  #3: Name ....***Skipped   0.01 sec".
PROGRESS = re.compile(r"Test\s+#\d+:\s+(?P<name>\S+)\s+\.*\s*\*+Skipped\b")
TOTALS = re.compile(r"\d+% tests passed")


def have(program):
    return shutil.which(program, path=os.environ.get("PATH", "") + ":/usr/sbin:/sbin") is not None


def succeeds(command):
    try:
        return subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                              check=False, timeout=30).returncode == 0
    except (OSError, subprocess.TimeoutExpired):
        return False


def uml_missing():
    uml = os.environ.get("TT_UML_BIN") or shutil.which("linux.uml")
    if not uml or not os.access(uml, os.X_OK):
        return True
    mods = "/usr/lib/uml/modules"
    try:
        trees = sorted(os.listdir(mods))
    except OSError:
        return True
    return not trees or not os.path.isfile(
        os.path.join(mods, trees[-1], "kernel/drivers/net/can/vcan.ko")) or not (
            have("ip") and have("insmod"))


def expected_skips(data_dir):
    """(name regex, why expected, does the condition hold here)."""
    no_root = os.geteuid() != 0
    no_netns = no_root or not have("ip") or not succeeds(["ip", "netns", "list"])
    return [
        (r"^RealData\.", "no MPI ball data",
         not os.path.isfile(os.path.join(data_dir, "mpi_ball_trajectories/no_spin_robot_simple.csv"))),
        (r"^(BallStatesReal|RallySimTest)\.", "no real rally balls",
         not os.path.isfile(os.path.join(data_dir, "deepmind_ball_states/rallies.json"))),
        (r"^StereoCalibration\.OpenCvSample", "no opencv-doc sample images",
         not os.path.isfile("/usr/share/doc/opencv-doc/examples/data/left01.jpg")),
        (r"^CandumpLog\.WriterOutputReadsBack", "no log2asc (can-utils)", not have("log2asc")),
        (r"^(UmlRun|DriveEmulatorOnVcan|ServoOnVcan)\.", "no user-mode Linux with vcan",
         uml_missing()),
        (r"^Compose\.", "no docker-compose", not have("docker-compose")),
        (r"^ComposeUml\.", "no user-mode Linux with vcan, or neither docker-compose nor python3-yaml",
         uml_missing() or not (have("docker-compose") or succeeds(["python3", "-c", "import yaml"]))),
        (r"^HostileClients\.", "no root, no ip netns or no openssl", no_netns or not have("openssl")),
        (r"^(TwoHosts|TwoHostsNames|TwoHostLink|MainJobTwoHosts)\.", "no root or no ip netns",
         no_netns),
        (r"^RuntimePackages\.", "no dpkg or ldd", not (have("dpkg") and have("ldd"))),
    ]


def skipped_tests(log_text):
    """Skipped tests from the progress lines and the summary (either suffices)."""
    names = [m.group("name") for m in PROGRESS.finditer(log_text)]
    in_summary = False
    for line in log_text.splitlines():
        if SUMMARY in line:
            in_summary = True
            continue
        if not in_summary:
            continue
        m = LINE.match(line)
        if m is None:
            if line.strip():
                in_summary = False  # the list ended
            continue
        if m.group("why").strip().lower() == "skipped" and m.group("name") not in names:
            names.append(m.group("name"))
    return names


def main(argv):
    if len(argv) < 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    try:
        with open(argv[1], encoding="utf-8", errors="replace") as f:
            text = f.read()
    except OSError as e:
        print(f"check_skips.py: cannot read {argv[1]}: {e.strerror}", file=sys.stderr)
        return 2
    if TOTALS.search(text) is None:
        print(f"check_skips.py: {argv[1]} holds no ctest summary ('N% tests passed')",
              file=sys.stderr)
        return 2
    here = os.path.dirname(os.path.abspath(__file__))
    data_dir = argv[2] if len(argv) > 2 else os.path.join(here, "..", "..", "shared", "data")
    table = expected_skips(data_dir)
    unexpected = []
    for name in skipped_tests(text):
        match = [(why, holds) for regex, why, holds in table if re.search(regex, name)]
        if match and match[0][1]:
            print(f"check_skips.py: expected skip: {name} ({match[0][0]})")
        elif match:
            unexpected.append(f"{name}: skipped, but this machine has what it needs "
                              f"(the skip is expected only with {match[0][0]})")
        else:
            unexpected.append(f"{name}: skipped, and no skip of it is expected anywhere")
    for u in unexpected:
        print(f"check_skips.py: ERROR: {u}", file=sys.stderr)
    if unexpected:
        print(f"check_skips.py: {len(unexpected)} unexpected skip(s) in {argv[1]}", file=sys.stderr)
        return 1
    print(f"check_skips.py: no unexpected skips in {argv[1]}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
