"""fcvr-vtk desktop application (Qt). Installed as ``fcvr_app``; the library never imports it.

How a panel plugs into the main window
--------------------------------------
:class:`~fcvr_app.window.MainWindow` is the frame: the 3-D view in the centre, a banner above it
for warnings and errors, the File / View / Help menus, and dock widgets the user can move, float,
close and bring back from *View → Panels*. A panel is an ordinary ``QWidget`` in its own module:

* it edits ``window.scene`` (the observed :class:`fcvr_vtk.scene.Scene`, the same object for the
  window's whole life, also across File → Open) and follows it with ``scene.observe``; it never
  talks to VTK objects the scene does not describe;
* when it needs the scan or the renderer it reads ``window.volume`` / ``window.handle`` and
  connects ``window.volume_changed`` (emitted after another scan was opened: a new volume and
  handle, the scene already updated for it);
* if it has a ``close_panel()`` method, the window calls it when it closes (stop observing);
* if it can show patient identifiers it has a ``conceal()`` method hiding them, which
  ``window.conceal_identifiers()`` calls before any picture of the whole window is taken.

Register it in :data:`fcvr_app.dock_panels.PANELS` (a factory ``window -> widget``, a title, a
dock area) and the window builds it, docks it and lists it under *View → Panels*; or add one at
run time with ``window.add_panel("Title", widget, area)``. Menu entries go through
``window.menu("File")`` (``"File"``, ``"View"``, ``"Help"``); exports use
``window.add_export_action(action)``, which puts them in the File menu's export section.
Long work goes to a worker (see :mod:`fcvr_app.worker`), never the GUI thread.
"""
