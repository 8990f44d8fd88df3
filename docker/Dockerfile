# One image with every ECE process, built with the same script as a developer machine and
# installed into /opt/ece/install (bin/ and share/ece/: configs, scenes, DDS profiles, IDL).
#   docker build -f docker/Dockerfile -t ece .
#   docker run --rm --network host --ipc=host -e ECE_DOMAIN_ID=42 ece ece_perception_fastdds
# --network host: the only DDS profile so far ("local") talks over 127.0.0.1 only.
# --ipc=host: Fast DDS shared memory between containers needs a shared IPC namespace.
# Not built in CI: no Docker engine runs on the project's machines (see README).
FROM debian:12
WORKDIR /opt/ece
COPY . /opt/ece
RUN ECE_BUILD_TYPE=Release ./deploy/setup.sh && cmake --install build --prefix /opt/ece/install \
    && rm -rf /var/lib/apt/lists/*
ENV ECE_DDS_PROFILE=local PATH=/opt/ece/install/bin:$PATH
CMD ["ece", "topic", "list"]
