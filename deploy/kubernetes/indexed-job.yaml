# A journey's frames as a Kubernetes Indexed Job: pod i renders its share of the frames
# (terrell animate --task env reads JOB_COMPLETION_INDEX, and TERRELL_TASK_COUNT, which must
# equal .spec.completions). Finished frames are skipped, so a restarted pod renders only what
# is missing. The output folder is a volume every pod mounts (ReadWriteMany).
# Then, in one pod or on a workstation: terrell animate journey-stars -o /out/stars --sheet 12
apiVersion: batch/v1
kind: Job
metadata:
  name: terrell-journey-stars
spec:
  completionMode: Indexed
  completions: 16
  parallelism: 16
  backoffLimit: 32
  template:
    spec:
      restartPolicy: OnFailure
      containers:
        - name: terrell
          image: terrell:latest
          args: ["animate", "journey-stars", "-o", "/out/stars", "--width", "3840", "--height", "2160", "--task", "env", "--quiet"]
          env:
            - name: TERRELL_TASK_COUNT
              value: "16"
          resources:
            requests:
              cpu: "16"
              memory: 4Gi
          volumeMounts:
            - name: out
              mountPath: /out
      volumes:
        - name: out
          persistentVolumeClaim:
            claimName: terrell-out
