"""The presentation layer: Plotly figure builders and the HTML reports.

Pure functions from a result to a figure dict or a page, used by the dashboards, the
worker and the CLI. It imports the engine's result types and nothing of the app or the worker.
"""
