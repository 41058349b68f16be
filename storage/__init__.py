"""The storage layer: SQL tables, sessions and the artifact store.

Both the app and the worker use it; it imports neither of them.
"""
