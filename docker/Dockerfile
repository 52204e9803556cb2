# The affordance-irl service: Python 3.11 plus a Java runtime, which HermiT (the OWL reasoner
# that owlready2 runs) needs. Build from the repository root (see docker/README.md):
#   docker build -f docker/Dockerfile -t affordance-irl .
FROM python:3.11-slim

RUN apt-get update \
 && apt-get install -y --no-install-recommends default-jre-headless \
 && rm -rf /var/lib/apt/lists/*

ENV PYTHONUNBUFFERED=1 \
    PIP_NO_CACHE_DIR=1 \
    PIP_DISABLE_PIP_VERSION_CHECK=1 \
    PATH=/opt/venv/bin:$PATH \
    AFFIRL_MODELS=/data/models

WORKDIR /src
COPY . .
# The steps of `make install`, into a virtualenv because tools/install_pracmln.sh works on one
# (pracmln cannot be installed from its own metadata on Python 3.11). The generated client is
# what a learner uses to reach a remote Advisor (--advisor-url); attrs is its runtime need.
RUN python -m venv /opt/venv \
 && pip install --quiet --upgrade pip setuptools wheel \
 && bash tools/install_pracmln.sh /opt/venv \
 && pip install --quiet . \
 && pip install --quiet --no-deps ./clients/python \
 && pip install --quiet "attrs>=22.2"

# Not root; the model store is a volume (compose.yaml), created here so it belongs to affirl.
RUN useradd --system --create-home --home-dir /home/affirl affirl \
 && mkdir -p /data/models && chown affirl /data/models
USER affirl
WORKDIR /home/affirl

EXPOSE 8000
# /health answers as soon as uvicorn listens (the default model may still be training).
HEALTHCHECK --interval=30s --timeout=5s --start-period=30s \
  CMD python -c "import urllib.request; urllib.request.urlopen('http://127.0.0.1:8000/health', timeout=4)"
CMD ["affirl", "serve", "--host", "0.0.0.0", "--port", "8000"]
