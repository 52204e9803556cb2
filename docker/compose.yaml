# docker compose -f docker/compose.yaml up --build
# AFFIRL_API_KEY comes from the shell (or docker/.env); left empty, the service refuses writes.
name: affordance-irl
services:
  affirl:
    build:
      context: ..
      dockerfile: docker/Dockerfile
    image: affordance-irl:latest
    ports:
      - "8000:8000"
    environment:
      AFFIRL_API_KEY: ${AFFIRL_API_KEY:-}
      AFFIRL_MODELS: /data/models
    volumes:
      # Trained models (the default one included) survive rebuilds and restarts.
      - models:/data/models
    restart: unless-stopped
volumes:
  models:
