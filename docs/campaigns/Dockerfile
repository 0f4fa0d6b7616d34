# An image with the `mopl` program for campaigns on a cluster. From the repository root:
#   docker build -f docs/campaigns/Dockerfile -t mopl:latest .
# (a .dockerignore naming `target` keeps the build directory out of the context).
FROM rust:1-bookworm AS build
WORKDIR /src
COPY . .
RUN cargo build --release -p mopl-scenarios

FROM debian:bookworm-slim
COPY --from=build /src/target/release/mopl /usr/local/bin/mopl
ENTRYPOINT []
