"""Progress of long calls: the caller's on_result callback and an optional tqdm bar."""

from typing import Callable, Optional

from .results import StreamedGrasp

OnResult = Optional[Callable[[StreamedGrasp], None]]


class Progress:
    """Calls ``on_result`` with each answer and advances a tqdm bar when ``bar`` is true.

    ``bar``: False, True (a tqdm bar on stderr, python3-tqdm / pip tqdm needed) or a dict of
    tqdm arguments. An exception raised by ``on_result`` ends the call that invoked it: it
    propagates to the caller, with a note naming the candidate."""

    def __init__(self, on_result: OnResult, bar, total: Optional[int], description: str):
        if on_result is not None and not callable(on_result):
            raise TypeError(f"on_result: {on_result!r} is not callable")
        self.on_result = on_result
        self.feasible = 0
        self.answered = 0
        self.bar = None
        if bar:
            try:
                from tqdm import tqdm
            except ImportError as error:
                raise ImportError("progress=True needs tqdm (apt-get install python3-tqdm, or "
                                  "pip install tqdm)") from error
            arguments = {"total": total, "desc": description, "unit": "grasp", "leave": False}
            if isinstance(bar, dict):
                arguments.update(bar)
            self.bar = tqdm(**arguments)

    def __call__(self, grasp: StreamedGrasp) -> None:
        self.answered += 1
        self.feasible += bool(grasp.feasible)
        if self.bar is not None:
            self.bar.update(1)
            self.bar.set_postfix(feasible=self.feasible, refresh=False)
        if self.on_result is not None:
            try:
                self.on_result(grasp)
            except BaseException as error:
                if hasattr(error, "add_note"):  # Python >= 3.11
                    error.add_note(f"(raised by on_result for candidate {grasp.index})")
                raise

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None

    def __enter__(self) -> "Progress":
        return self

    def __exit__(self, *exc_info) -> None:
        self.close()
