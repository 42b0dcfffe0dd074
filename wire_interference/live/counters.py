"""What the monitor counts: poses, updates, paths, twists and callback errors, with reasons."""

from dataclasses import dataclass

from wire_interference.live.log_throttle import shortened


@dataclass
class Counters:
    """The counts the summary status reports, and the last reason of each kind (shortened)."""

    accepted: int = 0
    rejected: int = 0
    last_rejection: str = ''
    errors: int = 0
    errors_since_reset: int = 0
    last_error: str = ''
    updates_accepted: int = 0
    updates_rejected: int = 0
    last_update_rejection: str = ''
    paths_checked: int = 0
    paths_refused: int = 0
    last_path_refusal: str = ''
    twists_rejected: int = 0
    last_twist_rejection: str = ''

    def reject(self, reason):
        """Count a pose that could not be used, keeping the reason."""
        self.rejected += 1
        self.last_rejection = shortened(reason)

    def update(self, rejection=None):
        """Count a parameter update: accepted, or refused for the reason ``rejection``."""
        if rejection is None:
            self.updates_accepted += 1
        else:
            self.updates_rejected += 1
            self.last_update_rejection = shortened(rejection)

    def path(self, refusal=None):
        """Count a path sent to ``~/check_path``: checked, or refused for ``refusal``."""
        if refusal is None:
            self.paths_checked += 1
        else:
            self.paths_refused += 1
            self.last_path_refusal = shortened(refusal)

    def error(self, where, error):
        """Count an unexpected exception caught by the node in callback ``where``."""
        self.errors += 1
        self.errors_since_reset += 1
        self.last_error = shortened(f'{where}: {type(error).__name__}: {error}')
