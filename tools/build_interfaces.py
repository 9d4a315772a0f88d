# SPDX-License-Identifier: MIT
"""Build a ROS 2 interface package (messages, services, actions) from its vendored definitions
and install it into the venv that runs this script, the way an ament build would lay it out,
without colcon or ament:

    .venv/bin/python tools/build_interfaces.py vendor/tf2_msgs vendor/simulation_interfaces

rosidl (from the pinned Jazzy wheels) generates the C structs, the C type supports (the
dispatcher, fastrtps_c, introspection_c), the type description and the Python module; the C/C++
compilers build them against the wheels' headers and libraries under .venv/include and
.venv/lib. The libraries go to .venv/lib, beside the wheels' own: the wheels'
ros_wheels_bootstrapper (a .pth file) re-executes every interpreter of the venv with that
directory on LD_LIBRARY_PATH, and rosidl_typesupport_c finds a package's type supports there
by name. The Python package goes to site-packages with a dist-info (so ``pip uninstall
tf2_msgs`` removes it all), the definitions to share/<package>/ and the package to the ament
index. Services and actions get the dependencies rosidl_generate_interfaces adds to them
(service_msgs; action_msgs for actions), whether package.xml names them or not.

It does nothing when the install matches the sources, this script and the installed ROS wheels
(a fingerprint in the dist-info), so ``make venv`` stays quick; ``--force`` rebuilds anyway.
Exits 1 with the reason on any failure.
"""
from __future__ import annotations

import argparse
import base64
import contextlib
import hashlib
import importlib.metadata
import io
import os
import re
import shutil
import subprocess
import sys
import sysconfig
import tempfile
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

INSTALLER = "sawtooth_twin tools/build_interfaces.py"  # marks the installs this script owns
ROS_ABI_DISTRIBUTIONS = re.compile(r"^ros[-_]")  # the wheels the build compiles against
# the interface kinds: folder -> file suffix, and the dependencies rosidl adds to each
KINDS = {"msg": ".msg", "srv": ".srv", "action": ".action"}
IMPLICIT_DEPENDS = {"msg": (), "srv": ("service_msgs",), "action": ("service_msgs", "action_msgs")}


class BuildError(Exception):
    """A step of the build or install failed; the message says which and what to do."""


@dataclass(frozen=True)
class Package:
    """A vendored interface package: ``source`` holds package.xml and msg/*.msg, srv/*.srv,
    action/*.action."""

    name: str
    version: str
    source: Path
    interfaces: tuple[str, ...]  # "msg/TFMessage.msg", "srv/StepSimulation.srv", ...
    depends: tuple[str, ...]  # what package.xml needs to build, and what rosidl adds


@dataclass(frozen=True)
class Venv:
    """Where things go: the venv's prefix and its site-packages."""

    prefix: Path
    site: Path

    @property
    def lib(self) -> Path:
        """Shared libraries, the wheels' and ours (on the bootstrapper's LD_LIBRARY_PATH)."""
        return self.prefix / "lib"

    @property
    def share(self) -> Path:
        """Package manifests, interface definitions, the ament index."""
        return self.prefix / "share"

    @property
    def index(self) -> Path:
        """The ament resource index (rosidl and ament_index_python look packages up here)."""
        return self.share / "ament_index" / "resource_index"


def build_depends(package_xml: Path) -> list[str]:
    """The packages a package.xml needs to build (<depend>, <build_depend>), in order."""
    tags = ("depend", "build_depend")
    root = ET.parse(package_xml).getroot()
    return list(dict.fromkeys(e.text.strip() for t in tags for e in root.iter(t) if e.text))


def read_package(source: Path) -> Package:
    """The vendored package at ``source``: its name, version, interfaces and dependencies."""
    xml = source / "package.xml"
    if not xml.is_file():
        raise BuildError(f"{source} has no package.xml")
    root = ET.parse(xml).getroot()
    name, version = root.findtext("name", "").strip(), root.findtext("version", "").strip()
    if not name or not version:
        raise BuildError(f"{xml} needs a <name> and a <version>")
    files = sorted(p.relative_to(source).as_posix() for d in KINDS for p in (source / d).glob("*"))
    others = [f for f in files if not f.endswith(KINDS[f.split("/")[0]])]
    if others:
        raise BuildError(f"{source}: {others[0]} is not an interface definition (allowed: "
                         f"{', '.join(f'{d}/*{s}' for d, s in KINDS.items())})")
    if not files:
        raise BuildError(f"{source} has no interface definitions (msg/*.msg, srv/*.srv, "
                         f"action/*.action)")
    implicit = [d for f in files for d in IMPLICIT_DEPENDS[f.split("/")[0]]]
    depends = tuple(dict.fromkeys([*build_depends(xml), *implicit]))
    return Package(name, version, source.resolve(), tuple(files), depends)


def dependency_closure(pkg: Package, venv: Venv) -> list[str]:
    """The installed interface packages ``pkg`` needs, directly or through others."""
    def is_interface(name: str) -> bool:
        return (venv.index / "rosidl_interfaces" / name).is_file()

    missing = [d for d in pkg.depends if not (venv.share / d / "package.xml").is_file()]
    if missing:
        raise BuildError(f"{pkg.name} depends on {', '.join(missing)}, not installed in "
                         f"{venv.prefix} (no share/{missing[0]}/package.xml)")
    out, todo = [], [d for d in pkg.depends if is_interface(d)]
    while todo:
        dep = todo.pop(0)
        if dep not in out:
            out.append(dep)
            todo += [d for d in build_depends(venv.share / dep / "package.xml")
                     if is_interface(d)]
    return out


def fingerprint(pkg: Package) -> str:
    """sha256 of what the build depends on: the vendored files, this script, the Python
    version and the installed ROS wheels' versions."""
    h = hashlib.sha256()
    for path in sorted(p for p in pkg.source.rglob("*") if p.is_file()):
        h.update(path.relative_to(pkg.source).as_posix().encode() + b"\0" + path.read_bytes())
    h.update(Path(__file__).read_bytes())
    h.update(sys.version.encode())
    wheels = sorted(f"{d.metadata['Name']}=={d.version}" for d in importlib.metadata.distributions()
                    if ROS_ABI_DISTRIBUTIONS.match(d.metadata["Name"] or ""))
    h.update("\n".join(wheels).encode())
    return h.hexdigest()


def dist_info(pkg: Package, venv: Venv) -> Path:
    """The dist-info directory of ``pkg``'s install."""
    return venv.site / f"{pkg.name}-{pkg.version}.dist-info"


def installed_by_us(pkg: Package, venv: Venv) -> list[Path]:
    """The dist-info directories of earlier installs of ``pkg`` by this script (any version).
    Refuses to go on if another installer put ``pkg`` there."""
    ours, theirs = [], []
    for info in venv.site.glob(f"{pkg.name}-*.*-info"):
        installer = info / "INSTALLER"
        mine = installer.is_file() and installer.read_text().strip() == INSTALLER
        (ours if mine else theirs).append(info)
    if theirs or ((venv.site / pkg.name).exists() and not ours):
        where = theirs[0] if theirs else venv.site / pkg.name
        raise BuildError(f"{pkg.name} is already installed in {venv.prefix} by something else "
                         f"({where}); uninstall it first")
    return ours


def up_to_date(pkg: Package, venv: Venv, stamp: str) -> bool:
    """Whether the install of ``pkg`` matches ``stamp`` and every file it recorded exists."""
    info = dist_info(pkg, venv)
    if not (info / "FINGERPRINT").is_file() or (info / "FINGERPRINT").read_text() != stamp:
        return False
    return all((venv.site / row.split(",")[0]).exists()
               for row in (info / "RECORD").read_text().splitlines() if row)


def require_tools() -> tuple[str, str, Path, Path]:
    """The C and C++ compilers ($CC/$CXX or the usual names), Python.h's and numpy's include
    directories; a clear error naming what is missing."""
    def compiler(env: str, names: tuple[str, ...], what: str) -> str:
        wanted = [os.environ[env]] if os.environ.get(env) else list(names)
        for name in wanted:
            if found := shutil.which(name):
                return found
        raise BuildError(f"no {what} compiler found (looked for {', '.join(wanted)}; set {env} "
                         f"to choose one): building the ROS message package needs gcc and g++, "
                         f"e.g. `apt-get install gcc g++`")
    cc = compiler("CC", ("cc", "gcc", "clang"), "C")
    cxx = compiler("CXX", ("c++", "g++", "clang++"), "C++")
    python_include = Path(sysconfig.get_paths()["include"])
    if not (python_include / "Python.h").is_file():
        raise BuildError(f"Python.h not found in {python_include}: install the Python "
                         f"{sys.version_info.major}.{sys.version_info.minor} development headers "
                         f"(e.g. `apt-get install python3-dev`)")
    try:
        import numpy  # the generated Python support code includes numpy's C API
    except ImportError as err:
        raise BuildError(f"numpy is not installed in {sys.prefix}: {err}") from err
    return cc, cxx, python_include, Path(numpy.get_include())


def generate(pkg: Package, deps: list[str], venv: Venv, build: Path) -> Path:
    """Run the rosidl generators into ``build``; returns the type description directory.
    Their console output is shown only if they fail."""
    os.environ["AMENT_PREFIX_PATH"] = str(venv.prefix)  # the generators find their templates
    # the generators come with the ROS wheels; imported here, after AMENT_PREFIX_PATH is set
    from rosidl_adapter import convert_to_idl
    from rosidl_generator_c.cli import GenerateC
    from rosidl_generator_py.cli import GeneratePython
    from rosidl_generator_type_description.cli import HashTypeDescription
    from rosidl_typesupport_c.cli import GenerateCTypesupport
    from rosidl_typesupport_fastrtps_c.cli import GenerateFastRTPSCTypesupport
    from rosidl_typesupport_introspection_c.cli import GenerateIntrospectionCTypesupport

    log = io.StringIO()
    adapter = build / "rosidl_adapter" / pkg.name
    includes = [str(venv.share / d) for d in deps]
    try:
        with contextlib.redirect_stdout(log), contextlib.redirect_stderr(log):
            idl = [convert_to_idl(pkg.source, pkg.name, Path(f), adapter)
                   for f in pkg.interfaces]
            files = [f"{adapter}:{p.relative_to(adapter).as_posix()}" for p in idl]
            described = build / "rosidl_generator_type_description" / pkg.name
            descriptions = HashTypeDescription("type_description").generate_type_hashes(
                pkg.name, files, includes, output_path=described)
            GenerateC("c").generate(pkg.name, files, includes,
                                    output_path=build / "rosidl_generator_c" / pkg.name,
                                    type_description_files=descriptions)
            for ext, folder in ((GenerateCTypesupport("c"), "rosidl_typesupport_c"),
                                (GenerateFastRTPSCTypesupport("fastrtps_c"),
                                 "rosidl_typesupport_fastrtps_c"),
                                (GenerateIntrospectionCTypesupport("introspection_c"),
                                 "rosidl_typesupport_introspection_c"),
                                (GeneratePython("py"), "rosidl_generator_py")):
                ext.generate(pkg.name, files, includes, output_path=build / folder / pkg.name)
    except Exception as err:
        raise BuildError(f"rosidl failed to generate {pkg.name}: {err!r}\n{log.getvalue()}"
                         ) from err
    return described


def compile_library(out: Path, sources: list[Path], *, compiler: str, std: str,
                    includes: list[Path], libs: list[str], lib_dirs: list[Path], rpath: str,
                    python: bool = False) -> None:
    """One shared library (or Python extension) from ``sources``. Unresolved symbols are a
    link error, except Python's in Python modules (the interpreter provides them)."""
    if not sources:
        raise BuildError(f"nothing generated for {out.name}")
    cmd = [compiler, "-shared", "-fPIC", "-O2", f"-std={std}", "-Wall",
           *[f"-I{p}" for p in includes], *map(str, sources), "-o", str(out),
           *[f"-L{p}" for p in lib_dirs], f"-Wl,-rpath,{rpath}",
           *([] if python else ["-Wl,--no-undefined"]), *[f"-l{lib}" for lib in libs]]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode != 0:
        raise BuildError(f"compiling {out.name} failed (exit {proc.returncode}):\n"
                         f"{' '.join(cmd)}\n{proc.stderr}{proc.stdout}")


def compile_all(pkg: Package, deps: list[str], venv: Venv, build: Path,
                tools: tuple[str, str, Path, Path]) -> dict[str, Path]:
    """Compile the generated code with ``tools`` (see require_tools); returns {installed
    name: built file} of the libraries (for .venv/lib) and of the Python extension (the key
    starting with the package name)."""
    cc, cxx, python_include, numpy_include = tools
    out = build / "lib"
    out.mkdir()
    gen = {k: build / k for k in ("rosidl_generator_c", "rosidl_typesupport_c",
                                  "rosidl_typesupport_fastrtps_c",
                                  "rosidl_typesupport_introspection_c", "rosidl_generator_py")}
    # the wheels' headers: include/ itself (fastcdr, fastrtps) and every include/<pkg>/ (the
    # ROS layout include/<pkg>/<pkg>/...: rcutils, rmw, the dependencies' messages, ...)
    headers = venv.prefix / "include"
    includes = [*gen.values(), headers, *sorted(
        p for p in headers.iterdir() if p.is_dir() and not p.name.startswith("python"))]
    lib_dirs = [out, venv.lib]
    p = pkg.name

    def each(kind: str) -> list[str]:
        return [f"{d}__{kind}" for d in deps]

    def sources(kind: str, pattern: str) -> list[Path]:
        return sorted(gen[kind].joinpath(p).rglob(pattern))

    targets = [  # (library, sources, compiler, libraries to link), in build order
        ("rosidl_generator_c", sources("rosidl_generator_c", "*.c"), cc,
         [*each("rosidl_generator_c"), "rosidl_runtime_c", "rcutils"]),
        ("rosidl_typesupport_introspection_c",
         sources("rosidl_typesupport_introspection_c", "*.c"), cc,
         [f"{p}__rosidl_generator_c", *each("rosidl_typesupport_introspection_c"),
          *each("rosidl_generator_c"), "rosidl_typesupport_introspection_c",
          "rosidl_runtime_c"]),
        ("rosidl_typesupport_fastrtps_c", sources("rosidl_typesupport_fastrtps_c", "*.cpp"), cxx,
         [f"{p}__rosidl_generator_c", *each("rosidl_typesupport_fastrtps_c"),
          *each("rosidl_generator_c"), "rosidl_typesupport_fastrtps_c",
          "rosidl_typesupport_fastrtps_cpp", "rosidl_runtime_c", "rmw", "fastcdr", "rcutils"]),
        # an action's type support is made of action_msgs' (CancelGoal, GoalStatusArray)
        ("rosidl_typesupport_c", sources("rosidl_typesupport_c", "*.cpp"), cxx,
         [f"{p}__rosidl_generator_c", *each("rosidl_typesupport_c"), "rosidl_typesupport_c",
          "rosidl_runtime_c"]),
    ]
    built = {}
    for kind, srcs, compiler, libs in targets:
        name = f"lib{p}__{kind}.so"
        compile_library(out / name, srcs, compiler=compiler,
                        std="c11" if compiler == cc else "c++17", includes=includes,
                        libs=libs, lib_dirs=lib_dirs, rpath="$ORIGIN")
        built[name] = out / name
    py_includes = [*includes, python_include, numpy_include]
    name = f"lib{p}__rosidl_generator_py.so"
    compile_library(out / name, sorted(gen["rosidl_generator_py"].joinpath(p).glob("*/_*_s.c")),
                    compiler=cc, std="c11", includes=py_includes, lib_dirs=lib_dirs,
                    libs=[f"{p}__rosidl_generator_c", f"{p}__rosidl_typesupport_c",
                          *each("rosidl_generator_py"), *each("rosidl_generator_c"),
                          "rosidl_runtime_c"], rpath="$ORIGIN", python=True)
    built[name] = out / name
    # The extension rosidl_generator_py imports ({pkg}_s__rosidl_typesupport_c); the wheels'
    # fastrtps_c and introspection_c extensions are never imported, so they are not built.
    ext = f"{p}_s__rosidl_typesupport_c{sysconfig.get_config_var('EXT_SUFFIX')}"
    to_lib = os.path.relpath(venv.lib, venv.site / p)
    entry = gen["rosidl_generator_py"] / p / f"_{p}_s.ep.rosidl_typesupport_c.c"
    compile_library(out / ext, [entry],
                    compiler=cc, std="c11", includes=py_includes, lib_dirs=lib_dirs,
                    libs=[f"{p}__rosidl_generator_py", f"{p}__rosidl_typesupport_c",
                          f"{p}__rosidl_generator_c", "rosidl_typesupport_c", "rosidl_runtime_c"],
                    rpath=f"$ORIGIN/{to_lib}", python=True)
    built[ext] = out / ext
    return built


def install(pkg: Package, deps: list[str], venv: Venv, build: Path, described: Path,
            built: dict[str, Path]) -> list[str]:
    """Copy the build into the venv (each file replaced whole, so a running process keeps
    the old one) after removing the files of an earlier install; returns the RECORD rows.
    The dist-info's INSTALLER comes first, so an interrupted install is still known as ours."""
    for old in installed_by_us(pkg, venv):
        record = old / "RECORD"
        for row in record.read_text().splitlines() if record.is_file() else []:
            path = venv.site / row.split(",")[0]
            if path.is_file() or path.is_symlink():
                path.unlink()
        shutil.rmtree(old)
    shutil.rmtree(venv.site / pkg.name, ignore_errors=True)  # stale __pycache__ of ours
    info = dist_info(pkg, venv)
    info.mkdir(parents=True)
    (info / "INSTALLER").write_text(INSTALLER + "\n")

    files: dict[Path, Path | str] = {}  # destination -> source file or text
    py = build / "rosidl_generator_py" / pkg.name
    for name, path in built.items():
        files[(venv.site / pkg.name if name.startswith(pkg.name) else venv.lib) / name] = path
    files[venv.site / pkg.name / "__init__.py"] = ""
    for path in sorted(py.glob("*/*.py")):  # msg/, srv/, action/: __init__.py and modules
        files[venv.site / pkg.name / path.relative_to(py)] = path
    share = venv.share / pkg.name
    files[share / "package.xml"] = pkg.source / "package.xml"
    if (pkg.source / "LICENSE").is_file():
        files[share / "LICENSE"] = pkg.source / "LICENSE"
    interfaces = []
    for definition in pkg.interfaces:
        stem = Path(definition).with_suffix("")
        files[share / definition] = pkg.source / definition
        files[share / f"{stem}.idl"] = build / "rosidl_adapter" / pkg.name / f"{stem}.idl"
        files[share / f"{stem}.json"] = described / f"{stem}.json"
        interfaces += [f"{stem}.idl", definition]
    files[venv.index / "packages" / pkg.name] = ""
    files[venv.index / "rosidl_interfaces" / pkg.name] = "\n".join(interfaces)
    files[venv.index / "package_run_dependencies" / pkg.name] = ";".join(
        [d for d in pkg.depends if d in deps] + ["rosidl_default_runtime"])

    files[info / "METADATA"] = (f"Metadata-Version: 2.1\nName: {pkg.name}\nVersion: {pkg.version}\n"
                                f"Summary: ROS 2 interface package built from {pkg.source}\n")
    records = [record_row(info / "INSTALLER", venv)]
    for dest, src in files.items():
        dest.parent.mkdir(parents=True, exist_ok=True)
        tmp = dest.with_name(f".{dest.name}.tmp")
        if isinstance(src, Path):
            shutil.copy2(src, tmp)
        else:
            tmp.write_text(src)
        os.replace(tmp, dest)
        records.append(record_row(dest, venv))
    return records


def record_row(path: Path, venv: Venv) -> str:
    """The dist-info RECORD row of an installed file: path from site-packages, sha256 in
    urlsafe base64 without padding, size."""
    digest = base64.urlsafe_b64encode(hashlib.sha256(path.read_bytes()).digest())
    return f"{os.path.relpath(path, venv.site)},sha256={digest.rstrip(b'=').decode()}," \
           f"{path.stat().st_size}"


def seal(pkg: Package, venv: Venv, records: list[str], stamp: str) -> None:
    """Write the fingerprint and RECORD, once the install loads: until then it is never
    taken as up to date."""
    info = dist_info(pkg, venv)
    (info / "FINGERPRINT").write_text(stamp)
    rows = [*records, record_row(info / "FINGERPRINT", venv),
            f"{os.path.relpath(info / 'RECORD', venv.site)},,"]
    (info / "RECORD").write_text("\n".join(rows) + "\n")


# the messages of each kind of interface that a check serializes (rosidl's Python classes)
PARTS = {"msg": ("",), "srv": (".Request", ".Response", ".Event"),
         "action": (".Goal", ".Result", ".Feedback", ".Impl.SendGoalService.Request",
                    ".Impl.GetResultService.Response", ".Impl.FeedbackMessage")}


def check_import(pkg: Package) -> None:
    """In a fresh interpreter of the venv, started the way a user would (no LD_LIBRARY_PATH
    of ours), import every interface, load its type support (a service's or an action's is the
    one rclpy's clients and servers take) and serialize a default message of each of its
    parts: the libraries must load."""
    lines = ["from rclpy.serialization import serialize_message",
             "from rclpy.type_support import check_for_type_support"]
    for definition in pkg.interfaces:
        kind, name = definition.split("/")[0], Path(definition).stem
        lines += [f"from {pkg.name}.{kind} import {name}", f"check_for_type_support({name})",
                  *(f"serialize_message({name}{part}())" for part in PARTS[kind])]
    code = "\n".join(lines) + "\n"
    env = {k: v for k, v in os.environ.items()
           if k not in ("LD_LIBRARY_PATH", "_ROS_WHEELS_BOOTSTRAP_COMPLETE", "AMENT_PREFIX_PATH")}
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=tempfile.gettempdir(), env=env)
    if proc.returncode != 0:
        raise BuildError(f"{pkg.name} was installed but does not load:\n{proc.stderr}")


def build_and_install(source: Path, build_root: Path, *, force: bool = False) -> str:
    """Build ``source`` (a vendored package) in ``build_root``/<name> and install it into this
    interpreter's venv, unless it is installed already; returns what was done."""
    if sys.prefix == sys.base_prefix:
        raise BuildError(f"run this with the project's venv (.venv/bin/python), not "
                         f"{sys.executable}: it installs into the interpreter's prefix")
    venv = Venv(Path(sys.prefix), Path(sysconfig.get_paths()["purelib"]))
    pkg = read_package(source)
    deps = dependency_closure(pkg, venv)
    stamp = fingerprint(pkg)
    installed_by_us(pkg, venv)  # refuses to replace another installer's package
    if not force and up_to_date(pkg, venv, stamp):
        return f"{pkg.name} {pkg.version} is up to date in {venv.prefix}"
    tools = require_tools()  # before anything is generated: a missing compiler fails first
    build = build_root.resolve() / pkg.name
    shutil.rmtree(build, ignore_errors=True)
    build.mkdir(parents=True)
    described = generate(pkg, deps, venv, build)
    built = compile_all(pkg, deps, venv, build, tools)
    records = install(pkg, deps, venv, build, described, built)
    check_import(pkg)
    seal(pkg, venv, records, stamp)
    return f"{pkg.name} {pkg.version} built and installed in {venv.prefix}"


def main(argv: list[str] | None = None) -> int:
    """Command line: build and install each package directory given."""
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("packages", nargs="+", type=Path,
                        help="vendored package directories (package.xml; msg/, srv/, "
                             "action/)")
    parser.add_argument("--build-dir", type=Path, default=Path("build/interfaces"),
                        help="where to generate and compile (default: build/interfaces)")
    parser.add_argument("--force", action="store_true", help="rebuild even if up to date")
    args = parser.parse_args(argv)
    for source in args.packages:
        try:
            done = build_and_install(source, args.build_dir, force=args.force)
            print(f"build_interfaces: {done}")
        except BuildError as err:
            print(f"build_interfaces: error: {err}", file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
