# Driver backends (added by the drivers issue).
