# openapi-python-client settings (clients/generate.sh passes this file).
project_name_override: affordance-irl-client
package_name_override: affordance_irl_client
