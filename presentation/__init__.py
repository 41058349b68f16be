"""The presentation layer: Plotly figure builders (``figures``), the HTML reports (``report``,
``report_montecarlo``) and the dashboards built from a result's files (``dashboard``,
``campaign_figures``, from the series read back by ``series``).

Pure functions from a result to a figure dict or a page, used by the dashboards, the
worker and the CLI. It imports the engine's result types and nothing of the app or the worker.
"""
