// The page's side of www/worker.js: each call is a promise of the worker's answer.
// Errors come back as Error objects that keep the bindings' `.field` (a JSON path).

export class WorkerClient {
  constructor(url) {
    this.url = url;
    this.nextId = 1;
    this.waiting = new Map();
    this.start();
  }

  /** A fresh worker; its answers resolve the waiting calls. */
  start() {
    this.failure = null;
    this.worker = new Worker(this.url, { type: 'module' });
    this.worker.onmessage = ({ data }) => {
      const call = this.waiting.get(data.id);
      if (!call) return;
      this.waiting.delete(data.id);
      if (data.error) {
        const error = new Error(data.error.message);
        error.field = data.error.field;
        call.reject(error);
      } else {
        call.resolve({ value: data.value, workerMs: data.workerMs });
      }
    };
    this.worker.onerror = (event) => {
      event.preventDefault();
      const error = new Error(`the synthesis worker failed: ${event.message || 'it could not start'}`
        + ' (is www/pkg/ built? scripts/serve.sh builds it)');
      this.rejectWaiting(error);
      this.failure = error;
    };
  }

  /** Rejects every call still waiting with `error`. */
  rejectWaiting(error) {
    for (const call of this.waiting.values()) call.reject(error);
    this.waiting.clear();
  }

  /**
   * Stops the worker mid-computation and starts a fresh one (which keeps nothing of the
   * old one's state); the calls still waiting reject with an Error whose `cancelled` is
   * true.
   */
  restart() {
    this.worker.terminate();
    const error = new Error('cancelled: a newer edit replaced this design');
    error.cancelled = true;
    this.rejectWaiting(error);
    this.start();
  }

  /** Runs `type` in the worker with `args`; resolves to `{ value, workerMs }`. */
  call(type, args = {}) {
    if (this.failure) return Promise.reject(this.failure);
    const id = this.nextId++;
    return new Promise((resolve, reject) => {
      this.waiting.set(id, { resolve, reject });
      this.worker.postMessage({ id, type, args });
    });
  }
}
