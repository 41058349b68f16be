"""The job contract shared by the app and the worker.

Task names, the Celery configuration and the one table of job types live here, so that
the app enqueues by name and the worker dispatches from the same table without either
importing the other.
"""
