"""Recordings (MCAP files of the bus) as numpy arrays or pandas frames."""
from . import _ntvarm


class Recording:
    """An MCAP recording: Recording("run/recording.mcap").

    topics: {topic: {"type": schema name, "count": messages}}.
    to_numpy(topic): {"log_time_ns", "publish_time_ns", "sequence", then every field of the message type}
    with one row per message in log-time order, as `recorder export --csv` writes them: scalars as 1-D
    arrays (float64, uint64 or int64; strings as object arrays), sequences such as q as 2-D arrays
    (messages x elements, NaN where a message had fewer elements than the widest).
    to_pandas(topic): the same as a DataFrame, sequences split into columns q1, q2, ... (needs pandas).
    """

    def __init__(self, path):
        self._r = _ntvarm._Recording(str(path))

    @property
    def path(self):
        return self._r.path

    @property
    def topics(self):
        return self._r.topics()

    @property
    def issues(self):
        """What the reader found wrong in the file (it reads on past damage)."""
        return self._r.issues

    def count(self, topic):
        return self.topics.get(topic, {}).get("count", 0)

    def to_numpy(self, topic):
        return self._r.to_numpy(topic)

    def to_pandas(self, topic):
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - pandas is installed by scripts/install-deps.sh
            raise ImportError("Recording.to_pandas needs pandas (Debian: python3-pandas)") from e
        columns = {}
        for name, values in self.to_numpy(topic).items():
            if getattr(values, "ndim", 1) == 2:
                for k in range(values.shape[1]):
                    columns[f"{name}{k + 1}"] = values[:, k]
            else:
                columns[name] = values
        return pd.DataFrame(columns)

    def __repr__(self):
        return f"<ntvarm.Recording {self.path!r}: {len(self.topics)} topics>"
