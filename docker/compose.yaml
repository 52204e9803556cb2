# Replicas over PostgreSQL: docker compose -f docker/compose.yaml up --build
# One PostgreSQL, two replicas of the service sharing it (models, training jobs, streams), and
# nginx in front, round robin with no stickiness, on http://localhost:8000. AFFIRL_API_KEY and
# POSTGRES_PASSWORD come from the shell (or docker/.env); left empty, the service refuses
# writes. Any replica answers any request; a replica lost mid-training leaves its job to the
# other (docs/replicas.md).
name: affordance-irl
x-replica: &replica
  build:
    context: ..
    dockerfile: docker/Dockerfile
  image: affordance-irl:latest
  # --workers 2: each replica adds up the metrics of its workers on /metrics
  command: ["affirl", "serve", "--host", "0.0.0.0", "--port", "8000", "--workers", "2"]
  depends_on:
    postgres:
      condition: service_healthy
  restart: unless-stopped
services:
  postgres:
    image: postgres:15
    environment:
      POSTGRES_USER: affirl
      POSTGRES_DB: affirl
      POSTGRES_PASSWORD: ${POSTGRES_PASSWORD:?set POSTGRES_PASSWORD}
    volumes:
      # models, job records and streams survive rebuilds and restarts
      - pgdata:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD", "pg_isready", "-U", "affirl", "-d", "affirl"]
      interval: 5s
      timeout: 3s
      retries: 20
    restart: unless-stopped
  replica-1:
    <<: *replica
    environment: &env
      AFFIRL_STORE: postgresql://affirl:${POSTGRES_PASSWORD}@postgres:5432/affirl
      AFFIRL_API_KEY: ${AFFIRL_API_KEY:-}
      AFFIRL_REPLICA: replica-1
  replica-2:
    <<: *replica
    environment:
      <<: *env
      AFFIRL_REPLICA: replica-2
  balancer:
    image: nginx:1.27
    volumes:
      - ./nginx.conf:/etc/nginx/nginx.conf:ro
    ports:
      - "8000:8000"
    depends_on: [replica-1, replica-2]
    restart: unless-stopped
volumes:
  pgdata:
