# PyInstaller recipe for the fcvr desktop bundle (one folder: dist/fcvr/, with the `fcvr`
# executable; `fcvr open` is the window). Build from an environment where the fcvr-vtk wheel and
# PyInstaller are installed, not from the editable development install:
#
#     pyinstaller --noconfirm --clean packaging/fcvr.spec
#
# Steps, size and the smoke check: packaging/README.md.
from PyInstaller.utils.hooks import collect_data_files, collect_submodules

# fcvr's own packages import their parts on first use (fcvr_vtk.__getattr__, CLI sub-commands,
# benchmark suites by name), so static analysis alone misses them
hidden = collect_submodules("fcvr_vtk") + collect_submodules("fcvr_app")
# pyvista and VTK load VTK's modules by name at run time (vtkmodules.all, the OpenGL and
# volume-rendering factories, the Qt interactor)
hidden += collect_submodules("vtkmodules", filter=lambda name: not name.startswith("vtkmodules.web"))
hidden += collect_submodules("pyvista", filter=lambda name: ".examples" not in name)
hidden += collect_submodules("pyvistaqt")

datas = collect_data_files("fcvr_glsl") + collect_data_files("fcvr_resources")
datas += collect_data_files("pyvista") + collect_data_files("skimage")

a = Analysis(
    ["fcvr_entry.py"],
    pathex=[],
    binaries=[],
    datas=datas,
    hiddenimports=hidden,
    excludes=["tkinter", "IPython", "jupyter_client", "ipykernel", "pytest", "trame"],
    noarchive=False,
    # fcvr_vtk's .py sources beside its bytecode: numba caches a compiled kernel only for a
    # function whose source file it can find (else every run compiles again: ~90 s per styled
    # render on a loaded 2-core machine); fcvr_entry.py points the cache at the user's cache
    module_collection_mode={"fcvr_vtk": "pyz+py"},
)
pyz = PYZ(a.pure)
exe = EXE(
    pyz,
    a.scripts,
    [],
    exclude_binaries=True,
    name="fcvr",
    console=True,  # the command line is part of the bundle; `fcvr open` opens the window
)
coll = COLLECT(exe, a.binaries, a.datas, name="fcvr")
