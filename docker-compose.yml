# Distributed mode: PostgreSQL, Redis, the API and N workers sharing one artifact volume.
#   docker compose up --build --scale worker=4
# Same entry points as embedded mode: `ascent api` (migrates on start) and `ascent worker`.
x-ascent-env: &ascent-env
  DATABASE_URL: postgresql://ascent:ascent@postgres:5432/ascent
  BROKER_URL: redis://redis:6379/0
  ARTIFACT_ROOT: /data/artifacts
  VAR_DIR: /data/var
  SECRET: ${ASCENT_SECRET:-change-me}
  JOB_TIME_LIMIT_S: "3600"
  HEARTBEAT_TIMEOUT_S: "30"
  MAX_ATTEMPTS: "3"

x-ascent-image: &ascent-image
  image: ascent:latest
  build:
    context: .
    dockerfile_inline: |
      FROM python:3.11-slim
      RUN apt-get update && apt-get install -y --no-install-recommends gcc && rm -rf /var/lib/apt/lists/*
      WORKDIR /srv/ascent
      COPY . .
      RUN pip install --no-cache-dir -e .

services:
  postgres:
    image: postgres:16
    environment:
      POSTGRES_USER: ascent
      POSTGRES_PASSWORD: ascent
      POSTGRES_DB: ascent
    volumes:
      - pgdata:/var/lib/postgresql/data
    healthcheck:
      test: ["CMD-SHELL", "pg_isready -U ascent -d ascent"]
      interval: 5s
      timeout: 3s
      retries: 20

  redis:
    image: redis:7
    command: ["redis-server", "--save", "", "--appendonly", "no"]
    healthcheck:
      test: ["CMD", "redis-cli", "ping"]
      interval: 5s
      timeout: 3s
      retries: 20

  api:
    <<: *ascent-image
    command: ["ascent", "api", "--host", "0.0.0.0", "--port", "8000"]
    environment: *ascent-env
    ports:
      - "127.0.0.1:8000:8000"
    volumes:
      - artifacts:/data
    depends_on:
      postgres:
        condition: service_healthy
      redis:
        condition: service_healthy
    healthcheck:
      test: ["CMD", "python", "-c", "import urllib.request; urllib.request.urlopen('http://127.0.0.1:8000/api/v1/health')"]
      interval: 10s
      timeout: 5s
      retries: 10

  worker:
    <<: *ascent-image
    command: ["ascent", "worker"]
    environment: *ascent-env
    volumes:
      - artifacts:/data
    depends_on:
      api:
        condition: service_healthy
    healthcheck:
      test: ["CMD-SHELL", "celery -A worker.main inspect ping -d celery@$$HOSTNAME --timeout 5"]
      interval: 30s
      timeout: 10s
      retries: 5

volumes:
  pgdata:
  artifacts:
