# A Debian 12 image with jig built: docker build -f docker/Dockerfile -t jig .
# then e.g. docker run --rm -it jig scripts/demo
FROM debian:12
RUN apt-get update -q && apt-get install -y -q --no-install-recommends ca-certificates sudo && \
    rm -rf /var/lib/apt/lists/*
WORKDIR /jig
COPY . /jig
RUN scripts/setup && rm -rf /var/lib/apt/lists/*
CMD ["scripts/demo"]
