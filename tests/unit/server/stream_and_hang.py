"""A client that opens a RefineStream, sends pre-serialized messages and then hangs until it is
killed (tests/unit/server/test_server_serving.cpp SIGKILLs it: a client that went away).

    stream_and_hang.py TARGET HEX_MESSAGE...

Each HEX_MESSAGE is a serialized frogger.v1.RefineStreamRequest; no generated stubs needed.
Prints "sent" once every message is written.
"""

import sys
import threading
import time

import grpc


def main() -> int:
    target, messages = sys.argv[1], [bytes.fromhex(m) for m in sys.argv[2:]]
    channel = grpc.insecure_channel(target)
    call = channel.stream_stream("/frogger.v1.GraspService/RefineStream",
                                 request_serializer=None, response_deserializer=None)
    all_sent = threading.Event()

    def requests():
        yield from messages
        all_sent.set()
        time.sleep(3600)  # keep the stream open; the test kills this process

    responses = call(requests())
    threading.Thread(target=lambda: [None for _ in responses], daemon=True).start()
    all_sent.wait(30)
    print("sent", flush=True)
    time.sleep(3600)
    return 0


if __name__ == "__main__":
    sys.exit(main())
