"""The report: the section list, figures, tables' checks and the HTML page."""
