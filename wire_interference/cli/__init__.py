"""The command-line tool ``wire-interference``: its commands, JSON documents and figures."""
