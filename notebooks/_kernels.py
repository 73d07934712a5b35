"""The notebooks' IPC kernel manager lives in the package (``flutterlab.app.kernels``); re-exported here."""

from flutterlab.app.kernels import IPCKernelManager, ThisPythonKernelManager  # noqa: F401
