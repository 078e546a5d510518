"""The build backend of `pip install .` (PEP 517, named in pyproject.toml): the package is built by CMake, as
command 1 of the README builds it, and its install components are packed into a wheel.

It needs nothing from the network and nothing beyond the standard library (pyproject.toml requires no build
packages), so pip's isolated build works offline: Debian's python3-pip, or pip in a venv made with
``python3 -m venv --system-site-packages``, which sees Debian's numpy.

- The CMake build folder is ``build`` in the checkout (the README's), or ``--config-settings build-dir=DIR``,
  or the environment's RFCORR_BUILD_DIR. A folder with no CMakeCache.txt is configured (Release, for the
  interpreter that runs pip); an existing one is used as it is configured, and built (a no-op when it is up
  to date). ``--config-settings jobs=N`` sets the build's parallelism (default: the CPU count).
- The wheel holds the package rfcorr (the compiled _rfcorr, its Python files and three.js for the viewer
  pages), the stages as scripts (pip puts them into the environment's bin/, on PATH) and three.js under
  share/rfcorr for rfcorr-colorize --html.
"""
import base64
import hashlib
import io
import os
import re
import shutil
import subprocess
import sys
import sysconfig
import tarfile
import tempfile
import zipfile

_NAME = "rfcorr"
_SUMMARY = "Dense non-rigid shape correspondence with random forests over the wave kernel signature"


def _source_dir():
    # pip runs the hooks in the source tree.
    return os.path.abspath(os.getcwd())


def _version():
    text = open(os.path.join(_source_dir(), "CMakeLists.txt"), encoding="utf-8").read()
    found = re.search(r"project\(\s*rfcorr\s+VERSION\s+([0-9][0-9.]*)", text)
    if not found:
        raise RuntimeError("CMakeLists.txt: no `project(rfcorr VERSION x.y.z ...)` to take the version from")
    return found.group(1)


def _setting(config_settings, key, env=None):
    value = (config_settings or {}).get(key)
    if value is None and env:
        value = os.environ.get(env)
    return value


def _log(message):
    print("rfcorr wheel: " + message, file=sys.stderr, flush=True)


def _run(command):
    _log(" ".join(command))
    result = subprocess.run(command)
    if result.returncode != 0:
        raise RuntimeError("`" + " ".join(command) + "` failed with exit code " + str(result.returncode) +
                           " (its output is above; pip shows it with -v)")


def _wheel_tag():
    interpreter = "cp" + str(sys.version_info[0]) + str(sys.version_info[1])
    soabi = sysconfig.get_config_var("SOABI") or ""
    found = re.match(r"cpython-(\d+)", soabi)
    abi = "cp" + found.group(1) if found else interpreter
    platform = sysconfig.get_platform().replace("-", "_").replace(".", "_")
    return interpreter + "-" + abi + "-" + platform


def _metadata():
    return ("Metadata-Version: 2.1\n"
            "Name: " + _NAME + "\n"
            "Version: " + _version() + "\n"
            "Summary: " + _SUMMARY + "\n"
            "Requires-Python: >=3.9\n"
            "Requires-Dist: numpy\n"
            "Requires-Dist: scipy\n")


def _wheel_file():
    return ("Wheel-Version: 1.0\n"
            "Generator: rfcorr wheel_backend\n"
            "Root-Is-Purelib: false\n"
            "Tag: " + _wheel_tag() + "\n")


def _dist_info():
    return _NAME + "-" + _version() + ".dist-info"


def _build_and_stage(config_settings, staging):
    """Configures (if needed), builds and installs the stages and python components into `staging`; returns
    the staged package folder and the staged prefix."""
    cmake = shutil.which("cmake")
    if cmake is None:
        raise RuntimeError("cmake is not on PATH (scripts/install-deps.sh installs it with the other build packages)")
    build = _setting(config_settings, "build-dir", "RFCORR_BUILD_DIR") or os.path.join(_source_dir(), "build")
    build = os.path.abspath(build)
    if not os.path.exists(os.path.join(build, "CMakeCache.txt")):
        _run([cmake, "-S", _source_dir(), "-B", build, "-DCMAKE_BUILD_TYPE=Release",
              "-DPython3_EXECUTABLE=" + sys.executable])
    jobs = str(_setting(config_settings, "jobs") or os.cpu_count() or 1)
    _run([cmake, "--build", build, "--target", "rfcorr_stages", "_rfcorr", "-j", jobs])
    for component in ("stages", "python"):
        _run([cmake, "--install", build, "--prefix", staging, "--component", component])
    packages = [root for root, _, files in os.walk(staging)
                if os.path.basename(root) == _NAME and "__init__.py" in files]
    if len(packages) != 1:
        raise RuntimeError(build + ": the install did not give one Python package rfcorr (found " +
                           str(len(packages)) + "); is the build configured with pybind11 (RFCORR_PYTHON)?")
    suffix = sysconfig.get_config_var("EXT_SUFFIX")
    if not os.path.exists(os.path.join(packages[0], "_rfcorr" + suffix)):
        built = [f for f in os.listdir(packages[0]) if f.startswith("_rfcorr")]
        raise RuntimeError(build + " built the module for another Python (" + ", ".join(built) + "; this pip runs " +
                           sys.executable + ", which loads _rfcorr" + suffix + "): give a new build folder, "
                           "pip install . --config-settings build-dir=build-" + os.path.basename(sys.executable))
    return packages[0]


def _record_line(arcname, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return arcname + ",sha256=" + digest + "," + str(len(data))


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    version = _version()
    name = _NAME + "-" + version + "-" + _wheel_tag() + ".whl"
    staging = tempfile.mkdtemp(prefix="rfcorr-wheel-")
    try:
        package = _build_and_stage(config_settings, staging)
        entries = []  # (arcname, file path or bytes, executable)
        for f in sorted(os.listdir(package)):
            if not f.endswith(".pyc"):
                entries.append((_NAME + "/" + f, os.path.join(package, f), False))
        data = _NAME + "-" + version + ".data"
        bindir = os.path.join(staging, "bin")
        for f in sorted(os.listdir(bindir)):
            entries.append((data + "/scripts/" + f, os.path.join(bindir, f), True))
        for root, _, files in os.walk(os.path.join(staging, "share")):
            for f in sorted(files):
                path = os.path.join(root, f)
                entries.append((data + "/data/" + os.path.relpath(path, staging), path, False))
        dist_info = _dist_info()
        entries.append((dist_info + "/METADATA", _metadata().encode(), False))
        entries.append((dist_info + "/WHEEL", _wheel_file().encode(), False))
        entries.append((dist_info + "/top_level.txt", (_NAME + "\n").encode(), False))
        os.makedirs(wheel_directory, exist_ok=True)
        target = os.path.join(wheel_directory, name)
        partial = target + ".partial"
        records = []
        with zipfile.ZipFile(partial, "w", zipfile.ZIP_DEFLATED) as wheel:
            for arcname, source, executable in entries:
                content = source if isinstance(source, bytes) else open(source, "rb").read()
                info = zipfile.ZipInfo(arcname, date_time=(1980, 1, 1, 0, 0, 0))
                info.external_attr = (0o100755 if executable else 0o100644) << 16  # S_IFREG: pip checks it
                info.compress_type = zipfile.ZIP_DEFLATED
                wheel.writestr(info, content)
                records.append(_record_line(arcname, content))
            records.append(dist_info + "/RECORD,,")
            info = zipfile.ZipInfo(dist_info + "/RECORD", date_time=(1980, 1, 1, 0, 0, 0))
            info.external_attr = 0o100644 << 16
            wheel.writestr(info, "\n".join(records) + "\n")
        os.replace(partial, target)
        _log("wrote " + target)
        return name
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    folder = os.path.join(metadata_directory, _dist_info())
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "METADATA"), "w", encoding="utf-8") as f:
        f.write(_metadata())
    with open(os.path.join(folder, "WHEEL"), "w", encoding="utf-8") as f:
        f.write(_wheel_file())
    return _dist_info()


def get_requires_for_build_wheel(config_settings=None):
    return []


def get_requires_for_build_sdist(config_settings=None):
    return []


def build_sdist(sdist_directory, config_settings=None):
    """The checkout's tracked files (git ls-files), or, without git, every file outside the build folders."""
    source = _source_dir()
    base = _NAME + "-" + _version()
    try:
        listed = subprocess.run(["git", "-C", source, "ls-files", "-z"], capture_output=True, check=True).stdout
        files = [f for f in listed.decode().split("\0") if f]
    except (OSError, subprocess.CalledProcessError):
        skip = re.compile(r"^(build[^/]*|\.git|\.deps|work|results)(/|$)")
        files = []
        for root, _, names in os.walk(source):
            for n in names:
                rel = os.path.relpath(os.path.join(root, n), source)
                if not skip.match(rel) and "__pycache__" not in rel:
                    files.append(rel)
    name = base + ".tar.gz"
    os.makedirs(sdist_directory, exist_ok=True)
    target = os.path.join(sdist_directory, name)
    with tarfile.open(target + ".partial", "w:gz") as tar:
        for rel in sorted(files):
            path = os.path.join(source, rel)
            if os.path.isfile(path):
                tar.add(path, arcname=base + "/" + rel, recursive=False)
        pkg_info = _metadata().encode()
        info = tarfile.TarInfo(base + "/PKG-INFO")
        info.size = len(pkg_info)
        tar.addfile(info, io.BytesIO(pkg_info))
    os.replace(target + ".partial", target)
    return name
