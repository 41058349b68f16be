"""The storage layer: SQL tables (``models``) and their migrations (``migrate``), engines and
sessions (``db``), and the artifact store (``artifacts``).

Both the app and the worker use it; it imports neither of them, nor the presentation layer.
"""
