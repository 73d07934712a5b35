"""The application layer: a flutter run from files, the ``flutterlab`` command and its HTML report.

* :mod:`.workflow` -- read, analyse, describe and write a run from files (shared by the command
  and the report template);
* :mod:`.command` -- the ``flutterlab`` command (``flutter``, ``report``, ``check``);
* :mod:`.html_report` -- ``flutterlab report``: the template ``templates/flutter_report.md``
  executed with papermill and written as one static HTML page;
* :mod:`.notebook` -- executing a parametrized notebook (path parameters, ``results_dir``);
* :mod:`.kernels` -- IPC (Unix-socket) kernel managers: no network port needed.
"""
